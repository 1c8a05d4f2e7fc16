# Pairwise registration: our coloured point-to-plane ICP (the default) against
# PCL's point-to-plane ICP, PCL's GICP and our coloured ICP after Park 2017.
#   build/bin/aom sweep configs/sweeps/registration.yaml --jobs 2
name: registration
description: icp_color_point_to_plane vs pcl_icp vs pcl_gicp vs colored_icp (paired over object and seed)
base: ../default.yaml
variants:
  - label: icp_color_point_to_plane   # default.yaml
  - label: pcl_icp
    set: {registration.plugin: pcl_icp}
  - label: pcl_gicp
    set: {registration.plugin: pcl_gicp}
  - label: colored_icp
    set: {registration.plugin: colored_icp}
objects: [milk_box_blue, cereal_box]
seeds: {from: 1, to: 3}
time_limit: 20m
baseline: icp_color_point_to_plane
metrics: [frame_rotation_deg_median, frame_translation_mm_median, loop_closure.1.before_deg, accuracy_mm, fscore_3mm,
          complete, compute_s, stage_seconds.registration.align]
