# The fault-injecting camera wraps the fixture camera (the reference scene);
# every rate is 0 by default.
camera: {plugin: faulty_camera, camera: inner}
inner: {plugin: fixture_camera, world: scene, width: 160, height: 120}
scene: {plugin: fixture_world, box_extents: [0.128, 0.257, 0.119]}
