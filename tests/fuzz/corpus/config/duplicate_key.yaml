# the same instance twice
camera: {plugin: fixture_camera}
camera: {plugin: fixture_camera, width: 200}
