# A small image keeps the conformance run fast.
camera: {plugin: sim_kinect_v1, world: world, width: 160, height: 120, fx: 131.25, fy: 131.25, cx: 79.5, cy: 59.5}
world: {plugin: mujoco_world}
