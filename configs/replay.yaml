# Replays a recording of `aom run --record` through the camera, arm and world
# slots: the perception side (segmenter, features, registration, loop
# optimiser) and the planning run again on identical frames, with no physics
# and no robot; the recorded ground truth feeds the evaluation (metrics.json,
# `aom eval`). Compare variants by changing one line, e.g.
#
#   aom run configs/default.yaml --record --out runs/recorded
#   aom run configs/replay.yaml --set camera.recording=runs/recorded --set registration.plugin=pcl_gicp
#
# camera.mode: follow (default) lets the recording lead where the variant's
# decisions depart from it (a loop that ends one push earlier or later, another
# support task); strict stops at the first difference and says where. See
# plugins/replay/README.md.
extends: default.yaml
run: {name: replay}

camera:
  plugin: replay_camera
  recording: ${AOM_RECORDING:-runs/recorded}   # the run folder of aom run --record
  mode: follow
arm: {plugin: replay_arm, camera: camera}
world: {plugin: replay_world, camera: camera}
