# parent of extends_parent_error.yaml
camera:
  plugin: fixture_camera
  width: 1
