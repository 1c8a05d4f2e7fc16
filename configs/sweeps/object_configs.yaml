# Every per-object config, each with its own object (no objects axis), one
# seed: the figures of "Objects" in the README come from this sweep.
#   build/bin/aom sweep configs/sweeps/object_configs.yaml --jobs 2
name: object_configs
description: the per-object configs on their own objects, seed 7
variants:
  - {label: soup_can, config: ../soup_can.yaml}
  - {label: spray_bottle, config: ../spray_bottle.yaml}
  - {label: ycb_cracker_box, config: ../ycb_cracker_box.yaml}
  - {label: ycb_sugar_box, config: ../ycb_sugar_box.yaml}
  - {label: ycb_tomato_soup_can, config: ../ycb_tomato_soup_can.yaml}
  - {label: ycb_mustard_bottle, config: ../ycb_mustard_bottle.yaml}
seeds: [7]
time_limit: 20m
metrics: [complete, completeness_3mm, fscore_3mm, accuracy_mm, loops, frames, wall_s, compute_s]
