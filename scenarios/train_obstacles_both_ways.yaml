description: >
  LOOK-ALIKE of test_base_square, test_irregular_room (shaped after the tests: the irregular room's four objects at its sizes, and the base test's randomisation); not for honest
  generalisation claims.
  Training with obstacles, both ways round: train_randomized_obstacles (the base square in
  the training room with four obstacles, every randomisation of the base test, people at
  0.5 to 1.2 times 0.55 m/s) with the person walking the loop anticlockwise (the paper's
  way, left turns only) or clockwise (right turns only), each with even odds per episode.
  The paper's training loop never turns right; the eight and the irregular room do.
world: worlds/training_room_obstacles.world
episodes: 1000
seed: 52
control_period: 0.5
person: {speed: 0.55, stride_length: 1.3}
trajectories:
  - {shape: polygon, points: [[-2, -2], [2, -2], [2, 2], [-2, 2]]}          # the paper's, anticlockwise
  - {shape: polygon, points: [[-2, -2], [-2, 2], [2, 2], [2, -2]]}          # the same, clockwise
robot_start: {behind: 2.0}
randomize:
  person_speed_scale: [0.5, 1.2]
  start_phase: [0.0, 1.0]
  light_intensity: [0.6, 1.3]
  light_direction_deg: 25
  wall_colour_jitter: 0.15
  floor_colour_jitter: 0.15
  clothing_colours: true
derived_from: [test_base_square, test_irregular_room]
