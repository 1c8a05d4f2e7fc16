# a range runs from `from` up to `to`
base: ../../../configs/default.yaml
variants: [{label: a}]
seeds: {from: 5, to: 2}
# expect: {dir}/seed_range_reversed.yaml:4: seeds: empty range: `to` (2) is below `from` (5)
