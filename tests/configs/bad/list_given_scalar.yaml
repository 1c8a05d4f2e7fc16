# a list parameter given one number
world:
  plugin: fixture_world
  box_extents: 0.1
# expect: {dir}/list_given_scalar.yaml:4: world.box_extents: expected a list of numbers, like [1, 2, 3]; got '0.1'
