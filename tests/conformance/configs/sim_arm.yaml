arm: {plugin: sim_arm, world: world}
world: {plugin: mujoco_world}
