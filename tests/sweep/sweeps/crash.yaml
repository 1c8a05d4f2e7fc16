# The tiny sweep with a cell made to crash: the object 'no_such_object'
# passes validation (any name is a string) and fails when the world is
# configured, so that cell's `aom run` exits 1; the other cell must finish.
name: crash
base: ../../../configs/default.yaml
set:
  features.plugin: orb
  camera: {width: 320, height: 240, fx: 262.5, fy: 262.5, cx: 159.5, cy: 119.5}
  pipeline: {max_loops: 1, loop_degrees: 90, max_pushes_per_loop: 4, map_voxel: 0.006, model_voxel: 0.006,
             model_smoothing_radius: 0}
  world.timestep: 0.004
  mesher.plugin: cgal_advancing_front
variants:
  - label: works
  - label: crashes
    set: {world.object: no_such_object}
seeds: [1]
metrics: [fscore_3mm, frames]
