# every cell's config is validated as aom run would; problems point here
base: ../../../configs/default.yaml
set:
  camera.widht: 320
variants:
  - label: a
  - label: b
    set: {features.plugin: orbb}
objects: [milk_box_blue, soup_can]
seeds: [1]
# expect: {dir}/overrides_checked_like_configs.yaml:4: camera.widht: unknown key; did you mean 'width'? (plugin sim_kinect_v1 accepts: world, width, height, fx, fy, cx, cy, look_at, distance, elevation_deg, azimuth_deg, noise, lateral_sigma_px, disparity_step_px, baseline, disparity_focal, range, max_incidence_deg, edge_jump, edge_dropout, rgb_sigma, rgb_offset, light_direction, ambient) (as --set camera.widht=320)
# expect: {dir}/overrides_checked_like_configs.yaml:8: features.plugin: unknown plugin 'orbb'; did you mean 'orb'? (aom plugins lists the installed ones) (as --set features.plugin=orbb)
