# The default job on the generated soup_can.
extends: default.yaml
run: {name: soup_can}
world: {object: soup_can}
