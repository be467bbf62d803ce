world: worlds/does_not_exist.world
