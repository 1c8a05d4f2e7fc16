# The default job on the generated spray_bottle (262 mm tall: a 60 mm round body, a trigger head on top).
# Only the world is described here: every algorithm setting is the default one, and what depends on
# the object is derived at run time from what the camera sees (the run folder's derived.yaml).
extends: default.yaml
run: {name: spray_bottle}
world: {object: spray_bottle}
