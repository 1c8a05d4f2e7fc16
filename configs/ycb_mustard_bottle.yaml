# The default job on the YCB mustard_bottle (Calli et al. 2015, CC BY 4.0), from the shared data folder:
# AOM_SHARED_DATA, default ../shared/data relative to the working folder (run from the repository root).
# Only the world is described here: every algorithm setting is the default one, and what depends on
# the object is derived at run time from what the camera sees (the run folder's derived.yaml).
extends: default.yaml
run: {name: ycb_mustard_bottle}
world:
  object: "mesh:${AOM_SHARED_DATA:-../shared/data}/ycb/mustard_bottle/textured.obj"
  mass: 0.603            # kg, ycb_mass.json
