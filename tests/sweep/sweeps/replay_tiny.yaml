# Two registrations replayed on one tiny recording (the test records it with
# tiny.yaml's settings and names it in AOM_SWEEP_TEST_RECORDING): 2 cells.
name: replay_tiny
base: ../../../configs/replay.yaml
set:
  features.plugin: orb
  pipeline: {max_loops: 1, loop_degrees: 90, max_pushes_per_loop: 4, map_voxel: 0.006, model_voxel: 0.006,
             model_smoothing_radius: 0}
  mesher.plugin: cgal_advancing_front
variants:
  - label: icp_color_point_to_plane
  - label: colored_icp
    set: {registration.plugin: colored_icp}
objects:
  - recording: ${AOM_SWEEP_TEST_RECORDING}
seeds: [1]
time_limit: 5m
metrics: [frame_rotation_deg_median, frames, wall_s]
