# without `base:` every variant needs its own `config:`
variants:
  - label: a
  - label: b
    config: ../../../configs/orb.yaml
seeds: [1]
# expect: {dir}/no_config.yaml:3: variants[1].config: no config: give the sweep a `base:` or this variant a `config:`
