# The default job on the YCB tomato_soup_can (Calli et al. 2015, CC BY 4.0), from the shared data folder:
# AOM_SHARED_DATA, default ../shared/data relative to the working folder (run from the repository root).
# Only the world is described here: every algorithm setting is the default one, and what depends on
# the object is derived at run time from what the camera sees (the run folder's derived.yaml).
extends: default.yaml
run: {name: ycb_tomato_soup_can}
world:
  object: "mesh:${AOM_SHARED_DATA:-../shared/data}/ycb/tomato_soup_can/textured.obj"
  mass: 0.349            # kg, ycb_mass.json
  object_start: [0.009, -0.084, 0]
