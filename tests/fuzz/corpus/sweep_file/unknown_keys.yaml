# misspelt keys, at the top and in a variant
base: base.yaml
variants:
  - label: a
    sett: {features.plugin: orb}
seeds: [1]
time_limt: 10m
