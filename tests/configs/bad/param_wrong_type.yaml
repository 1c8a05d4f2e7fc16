# an integer parameter given a word
camera:
  plugin: fixture_camera
  width: wide
# expect: {dir}/param_wrong_type.yaml:4: camera.width: expected an integer, got 'wide'
