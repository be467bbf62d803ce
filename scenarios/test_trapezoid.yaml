description: >
  Test 3 (paper: 0.46 over 50): a short trapezoid (12.0 m) whose first turn is very acute
  (a 145 degree turn at its south-east corner, 35 degrees inside), from a new start: the
  south-west corner, heading east, every episode.
world: worlds/training_room.world
episodes: 50
seed: 3001
person: {speed: 0.55}
trajectory:
  shape: polygon
  points: [[-2.5, -1.5], [2.5, -1.5], [-0.5, 0.6], [-1.5, 0.6]]
robot_start: {behind: 2.0}
randomize:
  person_speed_scale: [0.9, 1.1]
  light_intensity: [0.8, 1.2]
