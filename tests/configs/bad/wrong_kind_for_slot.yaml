# the camera slot takes a camera plugin
camera:
  plugin: fixture_arm
# expect: {dir}/wrong_kind_for_slot.yaml:3: camera.plugin: 'fixture_arm' is an arm plugin, but the slot 'camera' takes a camera plugin (aom plugins lists them by kind)
