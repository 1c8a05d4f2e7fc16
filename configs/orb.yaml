# Variant of default.yaml: ORB keypoints instead of ASIFT for the initial guess.
# aom run configs/orb.yaml; compare its metrics.json and loops.csv with the default's.
extends: default.yaml
run: {name: orb}
features: {plugin: orb}
