# The default job on the YCB tomato_soup_can (Calli et al. 2015, CC BY 4.0), from the shared data folder:
# AOM_SHARED_DATA, default ../shared/data relative to the working folder (run from the repository root).
extends: default.yaml
run: {name: ycb_tomato_soup_can}
world:
  object: "mesh:${AOM_SHARED_DATA:-../shared/data}/ycb/tomato_soup_can/textured.obj"
  mass: 0.349                # kg, ycb_mass.json
  # The mesh's origin lies 85 mm off the can's axis: this puts the can where the milk box stands, where
  # the WAM reaches the flips onto its top (from 85 mm off it reached none of them).
  object_start: [0.009, -0.084, 0]
push_planner:
  # A round side turns only by the friction at the fingers, which needs the contact well off the push line
  # through the axis: 20 mm in from the footprint's edge (14 mm off the axis) it turned 1-5 deg a push,
  # 8 mm in (26 mm off) 10-20 deg (measured with pushes from ground truth).
  edge_inset: 0.008
  push_distance: 0.03
  push_height: 0.04
registration:
  # Turning about its axis changes nothing of its shape: only the colour holds that rotation, and the
  # default 20 iterations at the fine level ended before it settled ("not converged": frames dropped,
  # loop 1 stopped at 39 deg after three in a row).
  max_iterations: [30, 80]
loop_optimizer: {plugin: pose_graph}  # closure 2.1 deg -> 1.2 deg; virtual_mate made it 3.9 deg
stability_checker:
  # Lying on its round side it rolls away under the first push, yet its contact band (the points within
  # 5 mm of the table) is a 36 mm strip that holds the centre of mass 18 mm inside; on an end the margin
  # is ~30 mm. 22 mm refuses the round sides.
  plugin: support_polygon
  min_margin: 0.022
pipeline:
  # 102 mm tall on 68 mm: it stands at 1.5 from the start and loop 1 turns it there; upside down (the
  # support change that shows its bottom) it stands the same, but the OBB's noise puts it just above 1.5.
  max_height_ratio: 1.8
features:
  # Every ASIFT view from the start (Yu & Morel): this texture gives few inliers in the horizontal views
  # that default.yaml describes first (sugar box: 48 of 54 pairs fell below 30 and needed all views).
  roll_span_deg: 180
