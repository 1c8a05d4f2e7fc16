# labels name folders: unique, no spaces or slashes
base: base.yaml
variants:
  - label: orb
  - label: orb
  - label: "with space"
  - set: {features.plugin: orb}
seeds: [1]
