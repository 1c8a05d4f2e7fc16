# a extends b extends a
extends: parts/cycle_partner.yaml
# expect: {dir}/parts/cycle_partner.yaml:2: extends: '{dir}/extends_cycle.yaml' is already being read: extends chains form a cycle
