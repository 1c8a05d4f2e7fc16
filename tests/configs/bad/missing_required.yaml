# box_extents has no default
world:
  plugin: fixture_world
  yaw_deg: 10
# expect: {dir}/missing_required.yaml:2: world.box_extents: missing required key (real[], full edge lengths x, y, z of the box); add 'box_extents: VALUE' to world
