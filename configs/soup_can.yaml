# The default job on the generated soup_can (a 66 x 102 mm cylinder with a printed label).
extends: default.yaml
run: {name: soup_can}
world: {object: soup_can}
push_planner:
  # A round side turns only by the friction at the fingers, which needs the contact well off the push line
  # through the axis: 20 mm in from the footprint's edge (13 mm off the axis) it turned 1-3 deg a push,
  # 20-30 mm off the axis 15-40 deg (measured with pushes from ground truth).
  edge_inset: 0.008
  push_distance: 0.03
  push_height: 0.04
registration:
  # Turning about its axis changes nothing of its shape: only the colour holds that rotation. The default
  # coarse level (12 mm voxels) averages the label away and slides the keypoint guess back towards no turn
  # (loop 1 estimated 258 deg in 60 pushes, closure 105 deg before optimisation; F 0.88); the fine level
  # alone, from the guess, keeps it (366 deg in 57 pushes, closure 3.6 deg; F 0.96).
  voxel_sizes: [0.004]
  max_correspondence_distances: [0.01]
  max_iterations: [80]
loop_optimizer: {plugin: pose_graph}
stability_checker:
  # Lying on its round side it rolls away, yet the points within 5 mm of the table form a 36 mm strip that
  # holds the centre of mass 18 mm inside; on an end the margin is ~30 mm. 22 mm refuses the round sides.
  plugin: support_polygon
  min_margin: 0.022
pipeline:
  # 102 mm tall on 66 mm: it stands at 1.55 from the start and loop 1 turns it there; upside down (the
  # support change that shows its bottom) it stands the same.
  max_height_ratio: 1.8
features:
  # The label is the only cue for the turn: ASIFT on the full-resolution crop (the default 0.5 halves the
  # inliers, and loop 1 estimated 293 deg in 60 pushes: no complete model).
  image_scale: 1.0
  # Every view from the start, as measured with this setting (default.yaml describes the horizontal
  # views first).
  roll_span_deg: 180
