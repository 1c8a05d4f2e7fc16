# one element out of range
world:
  plugin: fixture_world
  box_extents: [0.1, 5.0, 0.1]
# expect: {dir}/list_element_out_of_range.yaml:4: world.box_extents: element 1: 5 is out of range [0.005, 1] m
