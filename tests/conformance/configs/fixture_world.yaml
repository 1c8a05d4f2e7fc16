world: {plugin: fixture_world, box_extents: [0.128, 0.257, 0.119]}
