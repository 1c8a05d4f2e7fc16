# The fault campaign's job (configs/sweeps/faults.yaml, `make faults`): the
# default job in its fast variant (ORB guesses, a 6 mm voxel map, advancing
# front meshing: ~30-60 s a milk-box run) with the camera and the arm wrapped
# in the fault-injection decorators (plugins/faults). Every rate is 0 here, so
# this config models exactly as the undecorated one; each campaign variant
# raises one fault's rate. The injected faults go to the run folder's
# faults.jsonl, never to the pipeline.
extends: default.yaml
run: {name: faults}
sim_camera:
  plugin: sim_kinect_v1
  world: world
  distance: 0.8
  elevation_deg: 35
  noise: kinect_v1
sim_arm:
  plugin: sim_arm
  world: world
camera: {plugin: faulty_camera, camera: sim_camera}
arm: {plugin: faulty_arm, arm: sim_arm}
features: {plugin: orb}
mesher: {plugin: cgal_advancing_front}
pipeline:
  map_voxel: 0.006
  # A hung arm call (faulty_arm.hang_rate) is stopped by the watchdog well
  # before the default 600 s; the campaign then resumes the run.
  plugin_timeout_s: {arm: 60}
