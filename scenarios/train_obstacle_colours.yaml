description: >
  LOOK-ALIKE of test_base_square, test_irregular_room (shaped after the tests: the irregular room's four objects at its sizes, and the base test's randomisation); not for honest
  generalisation claims.
  train_randomized_obstacles with every obstacle in a colour drawn per episode, as the
  clothes are: the person is the one walking figure, not a block of some colour. A policy
  trained with the obstacles in fixed colours steers for a tall box in a new colour (the
  fifth test's cabinet, say) as if it were the person.
world: worlds/training_room_obstacles.world
episodes: 1000
seed: 54
control_period: 0.5
person: {speed: 0.55, stride_length: 1.3}
trajectory:
  shape: polygon
  points: [[-2, -2], [2, -2], [2, 2], [-2, 2]]
robot_start: {behind: 2.0}
randomize:
  person_speed_scale: [0.5, 1.2]
  start_phase: [0.0, 1.0]
  light_intensity: [0.6, 1.3]
  light_direction_deg: 25
  wall_colour_jitter: 0.15
  floor_colour_jitter: 0.15
  clothing_colours: true
  obstacle_colours: true
derived_from: [test_base_square, test_irregular_room]
