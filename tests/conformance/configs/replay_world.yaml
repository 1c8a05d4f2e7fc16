# The ground truth of the tiny synthetic recording, through its camera.
world: {plugin: replay_world, camera: camera}
camera: {plugin: replay_camera, recording: tests/replay/data/conformance_recording}
