# Variant of default.yaml: SE(3) pose graph in Ceres instead of virtual mates.
# aom run configs/pose_graph.yaml; compare its metrics.json and loops.csv with the default's.
extends: default.yaml
run: {name: pose_graph}
loop_optimizer: {plugin: pose_graph}
