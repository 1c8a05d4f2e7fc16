# objects: recording folders must exist and hold a recording; object or recording, not both
base: ../../../configs/replay.yaml
variants:
  - label: a
    set: {camera.recording: tests/replay/data/conformance_recording}
objects:
  - recording: /no/such/recording
  - recording:tests/sweep/bad
  - {label: both, object: milk_box_blue, recording: tests/replay/data/conformance_recording}
  - {label: ok, recording: tests/replay/data/conformance_recording}
seeds: [1]
# expect: {dir}/recordings.yaml:5: variants[1].set: camera.recording is the objects axis; a variant may not set it (remove `objects:` or this override)
# expect: {dir}/recordings.yaml:7: objects[1]: recording folder '/no/such/recording' not found (relative paths are from the working folder, as for aom run)
# expect: {dir}/recordings.yaml:8: objects[2]: folder 'tests/sweep/bad' holds no recording: it has neither associations.txt nor rgb.txt and depth.txt (the TUM RGB-D layout); give the folder of a run made with aom run --record or record: true
# expect: {dir}/recordings.yaml:9: objects[3].recording: give `object` or `recording`, not both: a cell either simulates an object or replays a recording
