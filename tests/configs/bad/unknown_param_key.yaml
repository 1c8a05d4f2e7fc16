# a misspelt parameter
camera:
  plugin: fixture_camera
  widht: 100
# expect: {dir}/unknown_param_key.yaml:4: camera.widht: unknown key; did you mean 'width'? (plugin fixture_camera accepts: world, width, height, focal_length, distance, elevation_deg, background, color)
