# ASIFT against ORB keypoints for each push step's initial guess: the method's
# choice (default.yaml) against configs/orb.yaml, on the milk box and the soup
# can, three seeds: 12 full-size runs. (cereal_box is left out for now: its
# runs stop at the first push, "no vertical face at the object's left edge".)
#   build/bin/aom sweep configs/sweeps/asift_vs_orb.yaml --jobs 2
# Results in runs/sweeps/asift_vs_orb/ (results.csv, summary.csv,
# comparison.csv, sweep_report.html); the same command again resumes.
name: asift_vs_orb
description: ASIFT vs ORB keypoints for the initial guess of each push step (paired over object and seed)
base: ../default.yaml
variants:
  - label: asift                 # default.yaml as it is
  - label: orb
    config: ../orb.yaml          # extends default.yaml, swaps features.plugin
objects: [milk_box_blue, soup_can]
seeds: {from: 1, to: 3}
time_limit: 20m
baseline: asift
metrics: [complete, completeness_3mm, fscore_3mm, accuracy_mm, chamfer_mm, frame_rotation_deg_median,
          frame_translation_mm_median, loops, frames, wall_s, compute_s]
