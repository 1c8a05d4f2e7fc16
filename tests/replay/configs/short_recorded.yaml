# short.yaml asking for its recording in the config (record: true, inherited
# by configs that extend this one) instead of `aom run --record`; one loop.
extends: short.yaml
record: true
run: {name: short_recorded}
pipeline: {max_loops: 1}
