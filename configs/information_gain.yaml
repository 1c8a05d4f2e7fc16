# Variant of default.yaml: expected information gain instead of the product of factors.
# aom run configs/information_gain.yaml; compare its metrics.json and loops.csv with the default's.
extends: default.yaml
run: {name: information_gain}
task_scorer: {plugin: information_gain}
