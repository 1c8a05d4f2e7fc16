# No OpenNI2 device in CI: the tiny fakenect-layout dump (32 x 24, depth in mm).
camera:
  plugin: openni2
  pose_file: tests/replay/data/conformance_recording/camera.yaml
  raw_dump: tests/hardware/data/kinect_dump_mm
  fx: 26.25
  fy: 26.25
  cx: 15.5
  cy: 11.5
