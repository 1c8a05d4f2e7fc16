# objects: a recording is replayed by a replay config, an object simulated: not in one axis
base: ../../../configs/replay.yaml
variants:
  - label: a
objects:
  - milk_box_blue
  - recording: tests/replay/data/conformance_recording
seeds: [1]
# expect: {dir}/recordings_mixed.yaml:6: objects: mixes recordings with generated objects or meshes: a recording is replayed by a replay config (configs/replay.yaml), an object is simulated by another; put them in two sweeps
