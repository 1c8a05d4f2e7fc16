# a list is not a sweep
- base: ../../../configs/default.yaml
# expect: {dir}/not_a_map.yaml:2: a sweep file must be a map of keys (name, base, variants, ...)
