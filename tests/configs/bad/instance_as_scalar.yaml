# an instance written as a bare plugin name
camera: fixture_camera
# expect: {dir}/instance_as_scalar.yaml:2: camera: an instance is a map with a 'plugin' key; write 'camera: {plugin: fixture_camera}'
