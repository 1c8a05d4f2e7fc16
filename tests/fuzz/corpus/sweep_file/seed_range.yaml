name: robustness
base: base.yaml
variants:
  - label: default
seeds: {from: 1, to: 10}
time_limit: 15m
metrics: [complete, completeness_3mm, loops]
