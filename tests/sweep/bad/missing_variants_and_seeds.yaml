# a sweep needs variants and seeds
base: ../../../configs/default.yaml
# expect: {dir}/missing_variants_and_seeds.yaml:1: variants: missing: a sweep needs at least one variant ({label: NAME, set: {...}} or {label: NAME, config: FILE})
# expect: {dir}/missing_variants_and_seeds.yaml:1: seeds: missing: a list of seeds ([1, 2, 3]) or a range ({from: 1, to: 3})
