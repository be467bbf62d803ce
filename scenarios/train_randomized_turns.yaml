description: >
  LOOK-ALIKE of test_base_square, test_trapezoid (shaped after the tests: the trapezoid's first leg and 145 degree turn, about 0.6 m apart, and the base test's randomisation); not for honest
  generalisation claims.
  Training beyond the paper, from scratch: the paper's base squared loop (drawn twice as
  often as each other loop), the same square clockwise, and two acute triangles that
  bring the person back past the robot (about 147 degree turns, left-handed and
  right-handed), all at least 1.5 m from the walls; every randomisation of the base test
  on every episode (person speed, start point, lighting, wall, floor and clothing colours).
world: worlds/training_room.world
episodes: 1000
seed: 41
control_period: 0.5
person: {speed: 0.55, stride_length: 1.3}
trajectories:
  - {shape: polygon, points: [[-2, -2], [2, -2], [2, 2], [-2, 2]]}          # the paper's, anticlockwise
  - {shape: polygon, points: [[-2, -2], [2, -2], [2, 2], [-2, 2]]}          # (twice as likely)
  - {shape: polygon, points: [[-2, -2], [-2, 2], [2, 2], [2, -2]]}          # the same, clockwise
  - {shape: polygon, points: [[-2.5, -2], [2, -2], [-1.5, 0.3]]}           # a 147 degree left turn
  - {shape: polygon, points: [[-2.5, 2], [2, 2], [-1.5, -0.3]]}            # a 147 degree right turn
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
