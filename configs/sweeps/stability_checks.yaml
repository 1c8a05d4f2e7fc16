# The method's OBB-centre stability check against the support polygon with a
# voxel centre of mass (configs/support_polygon.yaml), on a box, a can and a
# bottle: the support changes they allow decide how the hidden faces come
# into view.
#   build/bin/aom sweep configs/sweeps/stability_checks.yaml --jobs 2
name: stability_checks
description: obb_center vs support_polygon stability checkers (paired over object and seed)
base: ../default.yaml
variants:
  - label: obb_center            # default.yaml
  - label: support_polygon
    set: {stability_checker.plugin: support_polygon}
# spray_bottle's cells fail at the first push with default.yaml's arm: it is 262 mm tall, and the
# free-space move down to safe_height (0.2 m) would knock it over; the arm refuses that push by name.
# configs/spray_bottle.yaml (safe_height 0.32 m) is the job for that object on its own.
objects: [milk_box_blue, soup_can, spray_bottle]
seeds: {from: 1, to: 3}
time_limit: 20m
baseline: obb_center
metrics: [complete, completeness_3mm, fscore_3mm, accuracy_mm, ocplane_fraction, loops, frames, wall_s]
