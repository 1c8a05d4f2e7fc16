# The default job on the YCB cracker_box (Calli et al. 2015, CC BY 4.0), from the shared data folder:
# AOM_SHARED_DATA, default ../shared/data relative to the working folder (run from the repository root).
extends: default.yaml
run: {name: ycb_cracker_box}
world:
  object: "mesh:${AOM_SHARED_DATA:-../shared/data}/ycb/cracker_box/textured.obj"
  mass: 0.411                # kg, ycb_mass.json
pipeline:
  # It stands 213 mm tall on its 72 mm side from the start (ratio 3.0) and face pushes at the default 60 mm
  # do not tip it there (measured: 16 pushes, tilt < 0.2 deg). The only grasp that fits the 0.15 m opening
  # closes across those 72 mm, so every support change leaves it standing as tall (upside down, 3.0) or on
  # its narrow side (2.3): the default limit of 1.5 would refuse all of them.
  max_height_ratio: 3.2
features:
  # Every ASIFT view from the start (Yu & Morel): this texture gives few inliers in the horizontal views
  # that default.yaml describes first (sugar box: 48 of 54 pairs fell below 30 and needed all views).
  roll_span_deg: 180
