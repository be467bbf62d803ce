description: >
  Test 2 (paper: 0.38 over 50): the square rotated and reshaped: a 5 x 3 m rectangle
  turned 30 degrees about the room's centre.
world: worlds/training_room.world
episodes: 50
seed: 2001
person: {speed: 0.55}
trajectory:
  shape: polygon
  # corners of [+-2.5, +-1.5] rotated by 30 degrees
  points: [[-1.415, -2.549], [2.915, -0.049], [1.415, 2.549], [-2.915, 0.049]]
robot_start: {behind: 2.0}
randomize:
  person_speed_scale: [0.9, 1.1]
  start_phase: [0.0, 1.0]
  light_intensity: [0.8, 1.2]
