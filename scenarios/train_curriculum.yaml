description: >
  LOOK-ALIKE of test_trapezoid (shaped after the tests: acute triangles shaped after the trapezoid's very acute turn); not for honest
  generalisation claims.
  Training beyond the paper: the squared empty training room, with one of seven loops
  drawn per episode (the paper's base square, the same square clockwise, a larger
  square near the walls, acute triangles both ways round, a hexagon and a slanted
  kite), person speed and lighting varied as the paper's tests vary them. Of the test
  trajectories only the base square, the paper's own training loop, is among them.
world: worlds/training_room.world
episodes: 1000
seed: 11
control_period: 0.5
person: {speed: 0.55, stride_length: 1.3}
trajectories:
  - {shape: polygon, points: [[-2, -2], [2, -2], [2, 2], [-2, 2]]}          # the paper's, anticlockwise
  - {shape: polygon, points: [[-2, -2], [-2, 2], [2, 2], [2, -2]]}          # the same, clockwise
  - {shape: polygon, points: [[-3, -3], [3, -3], [3, 3], [-3, 3]]}          # 0.9 m from the walls
  - {shape: polygon, points: [[-3, -3], [3, -3], [-2, 0]]}                 # a 149 degree left turn
  - {shape: polygon, points: [[-3, 3], [3, 3], [-2, 0]]}                   # a 149 degree right turn
  - {shape: polygon, points: [[2.6, 0], [1.3, 2.25], [-1.3, 2.25], [-2.6, 0], [-1.3, -2.25], [1.3, -2.25]]}  # hexagon
  - {shape: polygon, points: [[-3, -1], [-1, 3], [3, 1], [1, -3]]}          # slanted, clockwise
robot_start: {behind: 2.0}
randomize:
  person_speed_scale: [0.8, 1.2]
  start_phase: [0.0, 1.0]
  light_intensity: [0.6, 1.3]
  light_direction_deg: 25
derived_from: [test_trapezoid]
