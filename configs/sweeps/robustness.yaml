# The default job's robustness runs: the milk box with randomised friction and
# push noise (configs/robustness.yaml), ten seeds. The figures of "Robustness"
# in the README come from this sweep.
#   build/bin/aom sweep configs/sweeps/robustness.yaml --jobs 2
name: robustness
description: the default job under friction jitter and push noise, ten seeds
base: ../robustness.yaml
variants:
  - label: default
seeds: {from: 1, to: 10}
time_limit: 15m
metrics: [complete, completeness_3mm, fscore_3mm, accuracy_mm, loops, frames, wall_s, compute_s]
