description: >
  Test 4 (paper: 0.51 over 50): a long eight-shaped loop (a lemniscate 8.8 m tip to tip
  along the room's diagonal, 23.1 m around) from a new start: the crossing point, every
  episode.
world: worlds/training_room.world
episodes: 50
seed: 4001
person: {speed: 0.55}
trajectory:
  shape: eight
  centre: [0, 0]
  half_length: 4.4
  yaw_deg: 45
robot_start: {behind: 2.0}
randomize:
  person_speed_scale: [0.9, 1.1]
  light_intensity: [0.8, 1.2]
