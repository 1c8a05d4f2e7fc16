# short.yaml replayed from a recording, one for one (mode strict): the test
# sets camera.recording to the folder `aom run short.yaml --record` wrote.
extends: short.yaml
run: {name: short_replay}
camera: {plugin: replay_camera, mode: strict}   # recording: set by the test (--set camera.recording=DIR)
arm: {plugin: replay_arm, camera: camera}
world: {plugin: replay_world, camera: camera}
