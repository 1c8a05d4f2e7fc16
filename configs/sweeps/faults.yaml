# The fault campaign of issue 20 (`make faults`, scripts/fault_campaign.py):
# configs/faults.yaml (the default job's fast variant with the camera and the
# arm wrapped in faulty_camera / faulty_arm) with one fault type raised per
# variant, on the milk box and two other objects, three seeds: 12 x 3 x 3 =
# 108 seeded runs. A run the kill fault ends (exit 86) or the watchdog stops
# after a hang (exit 3) is resumed (`aom run --resume`) by the campaign
# script, which counts it as lost unless the resume finishes. The rates are
# per call of the decorated device (per capture, per push, per support change).
name: faults
description: the fast default job under injected camera and arm faults
base: ../faults.yaml
variants:
  - {label: dropped_frames, set: {camera.drop_rate: 0.1}}
  - {label: depth_holes, set: {camera.depth_hole_rate: 0.2}}
  - {label: stale_frames, set: {camera.stale_rate: 0.1}}
  - {label: exposure, set: {camera.exposure_rate: 0.3}}
  - {label: push_slip, set: {arm.slip_rate: 0.1}}
  - {label: push_overshoot, set: {arm.overshoot_rate: 0.1}}
  - {label: nudge, set: {arm.nudge_rate: 0.05}}
  - {label: grasp_drop, set: {arm.drop_rate: 0.5}}
  - {label: wrong_side, set: {arm.wrong_side_rate: 0.5}}
  - {label: arm_error, set: {arm.throw_rate: 0.05}}
  - {label: arm_hang, set: {arm.hang_rate: 0.05, arm.hang_seconds: 120}}
  - {label: killed, set: {arm.kill_rate: 0.04}}
objects:
  - milk_box_blue
  - cereal_box
  - {label: cracker_box, object: "mesh:${AOM_SHARED_DATA:-../shared/data}/ycb/cracker_box/textured.obj", set: {world.mass: 0.411}}
seeds: {from: 1, to: 3}
time_limit: 15m
metrics: [complete, completeness_3mm, fscore_3mm, accuracy_mm, loops, frames, wall_s, compute_s]
