description: >
  LOOK-ALIKE of test_base_square, test_irregular_room (shaped after the tests: the irregular room's topology (an L room, a six-vertex loop of five left turns and one right), and the base test's randomisation); not for honest
  generalisation claims.
  Training in a second room shape: worlds/training_l_room.world, an L-shaped 10 x 10 m room
  with two boxes and two cylinders inside the loop, its 32 m loop walked anticlockwise
  (five left turns, one right) or clockwise (five right, one left), even odds per episode,
  with every randomisation of train_obstacles_both_ways, and every obstacle in a colour
  drawn per episode as the clothes are: a tall box in some colour is not a person. The
  paper trains in one square
  room; the fifth test's L-shaped room, its obstacles and its right turn are then new.
  This room has their kind, not their sizes, places or colours: the fifth test stays unseen.
world: worlds/training_l_room.world
episodes: 1000
seed: 53
control_period: 0.5
person: {speed: 0.55, stride_length: 1.3}
trajectories:
  - {shape: polygon, points: [[-4, -4], [0, -4], [0, 0], [4, 0], [4, 4], [-4, 4]]}   # anticlockwise
  - {shape: polygon, points: [[-4, -4], [-4, 4], [4, 4], [4, 0], [0, 0], [0, -4]]}   # clockwise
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
