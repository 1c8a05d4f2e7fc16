# A sweep small enough for the tests (about 3 s a cell): ORB keypoints, a
# 320 x 240 camera, four pushes, coarse voxels, no smoothing, a 4 ms physics
# step. Two loop optimisers on the milk box, two seeds: 4 cells.
name: tiny
base: ../../../configs/default.yaml
set:
  features.plugin: orb
  camera: {width: 320, height: 240, fx: 262.5, fy: 262.5, cx: 159.5, cy: 119.5}
  pipeline: {max_loops: 1, loop_degrees: 90, max_pushes_per_loop: 4, map_voxel: 0.006, model_voxel: 0.006,
             model_smoothing_radius: 0}
  world.timestep: 0.004
  mesher.plugin: cgal_advancing_front
variants:
  - label: virtual_mate
  - label: chained
    set: {loop_optimizer.plugin: chained}
objects: [milk_box_blue]
seeds: [1, 2]
time_limit: 5m
metrics: [fscore_3mm, completeness_3mm, accuracy_mm, frame_rotation_deg_median, frames, wall_s]
