# every problem is reported, in file order
seed: -1
camera:
  plugin: fixture_camera
  width: 8
  hieght: 100
arm:
  plugin: fixture_arn
# expect: {dir}/multiple_problems.yaml:2: seed: must be >= 0; got -1
# expect: {dir}/multiple_problems.yaml:5: camera.width: 8 is out of range [16, 4096] px
# expect: {dir}/multiple_problems.yaml:6: camera.hieght: unknown key; did you mean 'height'? (plugin fixture_camera accepts: world, width, height, focal_length, distance, elevation_deg, background, color)
# expect: {dir}/multiple_problems.yaml:8: arm.plugin: unknown plugin 'fixture_arn'; did you mean 'fixture_arm'? (aom plugins lists the installed ones)
