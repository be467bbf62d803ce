description: >
  LOOK-ALIKE of test_base_square, test_trapezoid (shaped after the tests: the base test's randomisation and acute triangles after the trapezoid's turn); not for honest
  generalisation claims.
  Training beyond the paper, everything at once: the seven loops of train_curriculum
  (one drawn per episode, acute turns that bring the person back past the robot among
  them) with every randomisation of the base test on every episode (person speed,
  start point, lighting, wall, floor and clothing colours).
world: worlds/training_room.world
episodes: 1000
seed: 31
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
  wall_colour_jitter: 0.15
  floor_colour_jitter: 0.15
  clothing_colours: true
derived_from: [test_base_square, test_trapezoid]
