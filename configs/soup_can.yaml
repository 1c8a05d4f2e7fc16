# The default job on the generated soup_can (a 66 x 102 mm cylinder with a printed label).
# Only the world is described here: every algorithm setting is the default one, and what depends on
# the object is derived at run time from what the camera sees (the run folder's derived.yaml).
extends: default.yaml
run: {name: soup_can}
world: {object: soup_can}
