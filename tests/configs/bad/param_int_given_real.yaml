# an integer parameter given a fraction
camera:
  plugin: fixture_camera
  height: 120.5
# expect: {dir}/param_int_given_real.yaml:4: camera.height: expected an integer, got '120.5'
