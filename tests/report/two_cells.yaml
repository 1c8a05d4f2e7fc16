# The report tests' sweep: tests/sweep/sweeps/tiny.yaml's settings (about a
# second a cell) on two objects, one seed: two cells, one per object, so that
# the sweep report shows a distribution per object and links two run reports.
name: report_two_cells
base: ../../configs/default.yaml
set:
  features.plugin: orb
  camera: {width: 320, height: 240, fx: 262.5, fy: 262.5, cx: 159.5, cy: 119.5}
  pipeline: {max_loops: 1, loop_degrees: 90, max_pushes_per_loop: 4, map_voxel: 0.006, model_voxel: 0.006,
             model_smoothing_radius: 0}
  world.timestep: 0.004
  mesher.plugin: cgal_advancing_front
variants:
  - label: default
objects: [milk_box_blue, cereal_box]
seeds: [3]
time_limit: 5m
metrics: [fscore_3mm, completeness_3mm, accuracy_mm, frame_rotation_deg_median, frames, wall_s]
