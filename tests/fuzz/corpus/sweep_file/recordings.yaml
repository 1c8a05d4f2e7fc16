base: base.yaml
variants:
  - label: r
objects:
  - {recording: rec, label: r1}
seeds: [1]
