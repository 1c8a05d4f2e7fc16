# Variant of default.yaml: support polygon + voxel centre of mass instead of the OBB-centre check.
# aom run configs/support_polygon.yaml; compare its metrics.json and loops.csv with the default's.
extends: default.yaml
run: {name: support_polygon}
stability_checker: {plugin: support_polygon}
