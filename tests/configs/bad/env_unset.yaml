# an environment variable that is not set, without a default
world: {plugin: fixture_world, box_extents: [0.1, 0.1, 0.1]}
camera:
  plugin: fixture_camera
  world: ${AOM_TEST_VARIABLE_THAT_IS_NOT_SET}
# expect: {dir}/env_unset.yaml:5: camera.world: environment variable AOM_TEST_VARIABLE_THAT_IS_NOT_SET is not set; set it or write ${AOM_TEST_VARIABLE_THAT_IS_NOT_SET:-default}
