family: bad-v1
splits: {train: [0, 9]}
room: {shapes: [rectangle, hexagon]}
