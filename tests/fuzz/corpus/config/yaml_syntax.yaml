# a flow map that is never closed
camera: {plugin: fixture_camera, width: 100
arm: {plugin: fixture_arm}
