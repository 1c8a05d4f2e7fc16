# The fixture camera renders the box of a fixture world: the reference scene.
camera: {plugin: fixture_camera, world: scene, width: 160, height: 120}
scene: {plugin: fixture_world, box_extents: [0.128, 0.257, 0.119]}
