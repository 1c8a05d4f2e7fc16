# refers to an arm where a world is needed
arm: {plugin: fixture_arm}
camera:
  plugin: fixture_camera
  world: arm
# expect: {dir}/instance_ref_wrong_kind.yaml:5: camera.world: 'arm' is an arm instance, but a world instance is needed here
