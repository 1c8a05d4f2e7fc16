# The arm replays the actions of the tiny synthetic recording through its camera.
arm: {plugin: replay_arm, camera: camera}
camera: {plugin: replay_camera, recording: tests/replay/data/conformance_recording}
