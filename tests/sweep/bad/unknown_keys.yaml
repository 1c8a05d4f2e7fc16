# misspelt keys, at the top and in a variant
base: ../../../configs/default.yaml
variants:
  - label: a
    sett: {features.plugin: orb}
seeds: [1]
time_limt: 10m
# expect: {dir}/unknown_keys.yaml:5: variants[1].sett: unknown key; did you mean 'set'? (allowed: label, config, set)
# expect: {dir}/unknown_keys.yaml:7: time_limt: unknown key; did you mean 'time_limit'? (allowed: name, description, base, set, variants, objects, object_key, seeds, repeat, time_limit, metrics, baseline, bootstrap)
