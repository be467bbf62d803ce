world: gazebo_style_actor.world
trajectory:
  shape: waypoints
  waypoints:
    - {time: 0, pose: [0, 0, 0, 0, 0, 0]}
    - {time: 2, pose: [1, 0, 0, 0, 0, 0]}
    - {time: 1, pose: [2, 0, 0, 0, 0, 0]}
