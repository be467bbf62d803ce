description: >
  LOOK-ALIKE of test_base_square (shaped after the tests: the base test itself: the same loop, room and randomisation); not for honest
  generalisation claims.
  Training with domain randomisation: the paper's training room and base squared loop,
  with every randomisation of the base test on every episode (person speed, start
  point, lighting, wall, floor and clothing colours), so a policy cannot find the
  person by one colour.
world: worlds/training_room.world
episodes: 1000
seed: 21
control_period: 0.5
person: {speed: 0.55, stride_length: 1.3}
trajectory:
  shape: polygon
  points: [[-2, -2], [2, -2], [2, 2], [-2, 2]]
robot_start: {behind: 2.0}
randomize:
  person_speed_scale: [0.8, 1.2]
  start_phase: [0.0, 1.0]
  light_intensity: [0.6, 1.3]
  light_direction_deg: 25
  wall_colour_jitter: 0.15
  floor_colour_jitter: 0.15
  clothing_colours: true
derived_from: [test_base_square]
