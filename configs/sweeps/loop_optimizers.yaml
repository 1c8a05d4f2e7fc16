# Loop optimisation: none (each frame keeps its chained pairwise pose) against
# virtual mates (the method's) and an SE(3) pose graph in Ceres.
#   build/bin/aom sweep configs/sweeps/loop_optimizers.yaml --jobs 2
name: loop_optimizers
description: chained (no loop optimisation) vs virtual_mate vs pose_graph (paired over object and seed)
base: ../default.yaml
variants:
  - label: none
    set: {loop_optimizer.plugin: chained}
  - label: virtual_mate          # default.yaml
  - label: pose_graph
    set: {loop_optimizer.plugin: pose_graph}
objects: [milk_box_blue, cereal_box]
seeds: {from: 1, to: 3}
time_limit: 20m
baseline: none
metrics: [loop_closure.1.before_deg, loop_closure.1.after_deg, loop_closure.1.after_mm, frame_rotation_deg_median,
          frame_translation_mm_median, accuracy_mm, fscore_3mm, complete, compute_s]
