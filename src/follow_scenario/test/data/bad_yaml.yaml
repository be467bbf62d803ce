world: gazebo_style_actor.world
trajectory: [unclosed
