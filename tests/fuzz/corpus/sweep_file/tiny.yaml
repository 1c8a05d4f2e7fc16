name: tiny
base: base.yaml
set:
  pipeline: {max_loops: 1, loop_degrees: 90}
  world.timestep: 0.004
variants:
  - label: a
  - label: b
    set: {pipeline.max_loops: 2}
objects: [milk_box_blue, {label: x, object: soup_can}]
seeds: [1, 2]
time_limit: 5m
metrics: [fscore_3mm, wall_s]
