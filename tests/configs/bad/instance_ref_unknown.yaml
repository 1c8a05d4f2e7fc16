# refers to an instance id that does not exist
world: {plugin: fixture_world, box_extents: [0.1, 0.1, 0.1]}
camera:
  plugin: fixture_camera
  world: wrld
# expect: {dir}/instance_ref_unknown.yaml:5: camera.world: no instance 'wrld' in the config (it must name a world instance); did you mean 'world'?
