# above the declared range, with a unit
camera:
  plugin: fixture_camera
  elevation_deg: 120
# expect: {dir}/param_real_out_of_range.yaml:4: camera.elevation_deg: 120 is out of range [5, 90] deg
