# The default job on the YCB sugar_box (Calli et al. 2015, CC BY 4.0), from the shared data folder:
# AOM_SHARED_DATA, default ../shared/data relative to the working folder (run from the repository root).
extends: default.yaml
run: {name: ycb_sugar_box}
world: {object: "mesh:${AOM_SHARED_DATA:-../shared/data}/ycb/sugar_box/textured.obj"}
