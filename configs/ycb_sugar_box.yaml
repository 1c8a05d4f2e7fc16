# The default job on the YCB sugar_box (Calli et al. 2015, CC BY 4.0), from the shared data folder:
# AOM_SHARED_DATA, default ../shared/data relative to the working folder (run from the repository root).
extends: default.yaml
run: {name: ycb_sugar_box}
world:
  object: "mesh:${AOM_SHARED_DATA:-../shared/data}/ycb/sugar_box/textured.obj"
  mass: 0.514                # kg, ycb_mass.json
push_planner:
  # It stands 175 mm tall on 49 x 94 mm: pushed at the default 60 mm (and at 45 mm) on a 94 mm face it
  # tips over at the first or second push; at 25-35 mm 16 pushes in a row leave it upright (measured
  # with pushes from ground truth, tests/sim). Lying down after the support change it is 49 mm tall.
  push_height: 0.03
  # A 50 mm push turned it 25-40 deg on a 94 mm face, too far for the keypoints (9-23 ASIFT inliers, identity
  # guesses, three frames in a row that did not register: loop 1 ended at 94 deg); 25 mm turns it ~13 deg.
  push_distance: 0.025
features:
  # Every ASIFT view from the start (Yu & Morel): this texture gives few inliers in the horizontal views
  # that default.yaml describes first (sugar box: 48 of 54 pairs fell below 30 and needed all views).
  roll_span_deg: 180
