world: gazebo_style_actor.world
person:
  speed: -0.5
