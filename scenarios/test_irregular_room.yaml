description: >
  Test 5 (paper: 0.59 over 100): a new, larger L-shaped room with two boxes and two
  cylinders, and its own 32.8 m trajectory around them (the world actor's script, walked
  with rounded corners).
world: worlds/irregular_room.world
episodes: 100
seed: 5001
person: {speed: 0.55}
trajectory:
  shape: polygon
  points: [[-4.6, -3.7], [4.8, -3.7], [4.8, -0.2], [0.8, -0.2], [0.8, 3.3], [-4.6, 3.3]]
robot_start: {behind: 2.0}
randomize:
  person_speed_scale: [0.9, 1.1]
  start_phase: [0.0, 1.0]
  light_intensity: [0.7, 1.3]
  light_direction_deg: 20
  wall_colour_jitter: 0.1
  floor_colour_jitter: 0.1
  clothing_colours: true
