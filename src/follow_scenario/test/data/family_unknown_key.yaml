family: bad-v1
splits: {train: [0, 9], test: [20, 29]}
room:
  shapes: [rectangle]
  colour: red
