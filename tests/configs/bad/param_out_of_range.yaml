# below the declared range
camera:
  plugin: fixture_camera
  width: 8
# expect: {dir}/param_out_of_range.yaml:4: camera.width: 8 is out of range [16, 4096] px
