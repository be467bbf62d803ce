family: bad-v1
splits: {train: [0, 9], test: [5, 29]}
