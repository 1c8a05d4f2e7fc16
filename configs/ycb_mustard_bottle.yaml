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
