# box_extents takes exactly three numbers
world:
  plugin: fixture_world
  box_extents: [0.1, 0.2]
# expect: {dir}/list_wrong_length.yaml:4: world.box_extents: expected 3 elements, got 2
