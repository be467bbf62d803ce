world: gazebo_style_actor.world
person: {height: 1.6, shirt: [0.2, 1.4, 0.1]}
