world: ../../../../scenarios/worlds/training_room.world
trajectory: {shape: polygon, points: [[-2, -2], [2, -2], [2, 2]]}
trajectories:
  - {shape: polygon, points: [[-2, -2], [2, -2], [2, 2]]}
