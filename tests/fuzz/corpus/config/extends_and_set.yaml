extends: base.yaml
seed: 11
record: true
pipeline:
  max_loops: 2
  loop_degrees: 90
arm: {plugin: fixture_arm, reach: 1.2}

#--base--
seed: 3
run: base
pipeline:
  max_pushes_per_loop: 4
  map_voxel: 0.006
camera:
  plugin: sim_camera
  width: 320

#--set--
pipeline.max_loops=3
camera.width=640
seed=7
