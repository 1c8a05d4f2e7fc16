# Pairwise registration variants re-run on recorded frames: every cell replays
# the same recording through configs/replay.yaml (replay_camera, replay_arm,
# replay_world: no physics, no robot), so the variants differ only in what
# they compute. The recording's ground truth gives the pose errors.
#
#   build/bin/aom run configs/default.yaml --record --out runs/recorded
#   build/bin/aom sweep configs/sweeps/replay_registration.yaml --jobs 2
#
# An entry `recording: FOLDER` (or `recording:FOLDER`, or {label, recording})
# makes the cell run with --set camera.recording=FOLDER instead of
# --set world.object=...; the folder must hold a recording (rgb.txt and
# depth.txt or associations.txt, as `aom run --record` or `record: true`
# writes). Paths are relative to the working folder, ${VAR} is expanded as for
# mesh: entries; the label is the folder's name unless given. Recordings and
# simulated objects cannot share one axis (one needs a replay config, the
# other a simulation).
name: replay_registration
description: icp_color_point_to_plane vs pcl_icp vs pcl_gicp vs colored_icp on identical recorded frames
base: ../replay.yaml
variants:
  - label: icp_color_point_to_plane   # default.yaml
  - label: pcl_icp
    set: {registration.plugin: pcl_icp}
  - label: pcl_gicp
    set: {registration.plugin: pcl_gicp}
  - label: colored_icp
    set: {registration.plugin: colored_icp}
objects:
  - recording: ${AOM_RECORDING:-runs/recorded}
  # - {label: milk_box_lab, recording: "${AOM_SHARED_DATA:-../shared/data}/recordings/milk_box"}
# Replay follows the recording (camera.mode: follow); seeds change only the
# perception's own random draws (RANSAC), not the frames.
seeds: [1, 2]
time_limit: 20m
baseline: icp_color_point_to_plane
metrics: [frame_rotation_deg_median, frame_translation_mm_median, loop_closure.1.before_deg, accuracy_mm, fscore_3mm,
          complete, compute_s, stage_seconds.registration.align]
