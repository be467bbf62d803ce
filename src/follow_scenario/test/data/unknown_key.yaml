world: gazebo_style_actor.world
episodes: 10
randomise:
  start_phase: [0, 1]
