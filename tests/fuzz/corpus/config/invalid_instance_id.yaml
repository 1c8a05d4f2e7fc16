# instance ids are lower_snake_case
Camera2:
  plugin: fixture_camera
