# The default job on the generated spray_bottle.
extends: default.yaml
run: {name: spray_bottle}
world: {object: spray_bottle}
