# Variant of default.yaml without loop optimisation: every frame keeps its chained pairwise pose (the baseline).
# aom run configs/no_loop_optimization.yaml; compare its metrics.json and loops.csv with the default's.
extends: default.yaml
run: {name: no_loop_optimization}
loop_optimizer: {plugin: chained}
