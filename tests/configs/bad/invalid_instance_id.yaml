# instance ids are lower_snake_case
Camera2:
  plugin: fixture_camera
# expect: {dir}/invalid_instance_id.yaml:2: Camera2: instance ids are lower_snake_case ([a-z][a-z0-9_]*)
