# The default job on the YCB mustard_bottle (Calli et al. 2015, CC BY 4.0), from the shared data folder:
# AOM_SHARED_DATA, default ../shared/data relative to the working folder (run from the repository root).
extends: default.yaml
run: {name: ycb_mustard_bottle}
world:
  object: "mesh:${AOM_SHARED_DATA:-../shared/data}/ycb/mustard_bottle/textured.obj"
  mass: 0.603                # kg, ycb_mass.json
push_planner:
  # 191 mm tall on a rounded 97 x 67 mm footprint: pushed at the default 60 mm it tipped over after 16 pushes
  # (and its round sides turned it 1-3 deg a push), at 35 mm after 17; at 25 mm loop 1 turned it 403 deg in
  # 50 pushes (seed 7). 10 mm in from the footprint's edge turns its round sides (pushes from ground truth:
  # 10-29 deg); 30 mm pushes turned it 15-40 deg, too far for the keypoints (11-120 ASIFT inliers, three
  # frames in a row that did not register), 20 mm ~10 deg.
  push_height: 0.025
  edge_inset: 0.01
  push_distance: 0.02
  # Drift-correction pushes turned it back 8-15 deg at a time (loop 1 seed 7: 50 frames for 403 deg, wiggling
  # at 142-175 and 325-345 deg). Preferring a longer-lever side (0.6 -> 0.9) gives 41 frames for 405 deg. With
  # pose_graph and the 9 mm smoothing below, F at 3 mm seeds 7/3/1: 0.971/0.935/0.937 (default here 0.940/0.650/0.904).
  min_lever_ratio: 0.9
loop_optimizer:
  # virtual_mate left loop 1's yaw up to 10.8 deg off mid-loop (mean 5.7) with a 3.5 deg closure error; pose_graph
  # 4.4 deg (mean 1.7), closure 3.5 -> 0.08 deg; precision at 3 mm 0.929 -> 0.959 (seed 7), 0.911 -> 0.948 (seed 1).
  plugin: pose_graph
pipeline:
  # 6 -> 9 mm: precision at 3 mm 0.957 -> 0.975, accuracy 1.18 -> 1.07 mm, completeness 0.968 -> 0.967 (seed 7, with
  # the two changes above); seeds 3/1 F 0.927 -> 0.935, 0.924 -> 0.937.
  model_smoothing_radius: 0.009
  # The bottom (the loop-1 support face) is seen only in loop 2, in a few frames at 51-80 deg incidence, so its
  # points are sparser than the rest of the model: the global outlier removal after the merge dropped 509 of its
  # 1107 points (mean 20-NN distance 3.36 mm against a threshold of 3.33 mm) although the map counted it as seen,
  # and the 9 mm MLS rounded its rim off. Seed 7: completeness at 3 mm 0.967 -> 0.9925, F 0.971 -> 0.986,
  # accuracy 1.07 -> 1.03 mm (local merge filter alone: 0.987; normal limit alone: 0.969). Seeds 1/3 unchanged
  # (loop 2 is cut short there: C 0.906/0.913).
  model_merge_outlier_filter: local
  model_smoothing_max_normal_deg: 45
features:
  # Every ASIFT view from the start (Yu & Morel): this texture gives few inliers in the horizontal views
  # that default.yaml describes first (sugar box: 48 of 54 pairs fell below 30 and needed all views).
  roll_span_deg: 180
