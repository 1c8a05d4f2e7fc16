# The default job on the generated spray_bottle (262 mm tall: a 60 mm round body, a trigger head on top).
extends: default.yaml
run: {name: spray_bottle}
world: {object: spray_bottle}
arm:
  # The free-space move from the park pose runs down to safe_height over the object: at the default 0.2 m
  # the fingers swept through the neck and head and knocked it over before the first push began (tilted
  # 56 deg at 'above the push'). 0.32 m clears its top by 58 mm.
  safe_height: 0.32
  # Pushed off-centre its round body slides sideways off the finger tips, and at 20 deg the palm's lower
  # front edge (21 mm behind the tips, 90 mm above them) reached the body at 128 mm: it rocked 4-8 deg and
  # was dragged back 30 mm with the gripper. At 30 deg (36 mm behind) nothing above 47 mm touches it.
  push_tilt_deg: 30
push_planner:
  # A round side turns only by the friction at the fingers (as soup_can.yaml): 8 mm in from the edge it
  # turned ~5 deg a push on average (20 mm in, at 60 mm: 3 deg in 60 pushes). Before the tilt above, loop 1
  # stopped at 144 deg with 30 mm pushes and the default max_drift, at 163 deg with these.
  edge_inset: 0.008
  push_distance: 0.02
  push_height: 0.04
  max_drift: 0.04
registration:
  # As soup_can.yaml: only the colour holds a turn about the axis; the fine level alone keeps it.
  voxel_sizes: [0.004]
  max_correspondence_distances: [0.01]
  max_iterations: [80]
loop_optimizer: {plugin: pose_graph}
stability_checker:
  # Lying on its round side it rolls (as the cans): 22 mm refuses that.
  plugin: support_polygon
  min_margin: 0.022
features:
  # Every ASIFT view from the start (Yu & Morel): this texture gives few inliers in the horizontal views
  # that default.yaml describes first (sugar box: 48 of 54 pairs fell below 30 and needed all views).
  roll_span_deg: 180
