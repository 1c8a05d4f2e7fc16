# A tiny synthetic recording (6 frames of 32 x 24, 5 actions, ground truth),
# written by aom_hardware_tests' RecordingData.DISABLED_WriteConformanceRecording.
camera: {plugin: replay_camera, recording: tests/replay/data/conformance_recording}
