description: >
  Test 1 (paper: failure rate 0.28 over 50 episodes): the training trajectory under other
  agent and world settings: person speed varied +-20%, lighting level and direction,
  wall, floor and clothing colours randomised.
world: worlds/training_room.world
episodes: 50
seed: 1001
person: {speed: 0.55}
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
