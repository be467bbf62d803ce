description: >
  Training: the squared empty room and the base squared loop (a 4 x 4 m square centred in
  the 8 x 8 m room) walked at 0.55 m/s; each episode starts at a random point of the loop
  with the robot 2 m behind the person on the path.
world: worlds/training_room.world
episodes: 1000
seed: 1
control_period: 0.5
person: {speed: 0.55, stride_length: 1.3}
trajectory:
  shape: polygon
  points: [[-2, -2], [2, -2], [2, 2], [-2, 2]]
robot_start: {behind: 2.0}
randomize:
  start_phase: [0.0, 1.0]
