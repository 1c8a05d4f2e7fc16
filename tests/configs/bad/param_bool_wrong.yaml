# booleans are true or false
camera:
  plugin: fixture_camera
  color: yes
# expect: {dir}/param_bool_wrong.yaml:4: camera.color: expected true or false, got 'yes'
