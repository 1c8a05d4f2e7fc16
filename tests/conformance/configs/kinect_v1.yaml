# No Kinect in CI: a tiny raw dump in libfreenect's fakenect layout (32 x 24,
# depth in mm, written by aom_hardware_tests' RawDumps.DISABLED_WriteConformanceDump).
camera:
  plugin: kinect_v1
  pose_file: tests/replay/data/conformance_recording/camera.yaml
  raw_dump: tests/hardware/data/kinect_dump_mm
  fx: 26.25
  fy: 26.25
  cx: 15.5
  cy: 11.5
