# The acceptance sweep (acceptance.yaml) with a second variant: ICP levels
# that end only on the tolerances (registration.update_sigma_tolerance 0), for
# the comparison in docs/performance.md (2026-12-22, runs/acceptance/round3).
# Run: build/bin/aom sweep configs/sweeps/acceptance_sigma.yaml --jobs 2.
name: acceptance_sigma
description: the acceptance sweep, and beside it the same with registration.update_sigma_tolerance 0
base: ../default.yaml
variants:
  - label: default
  - label: nosigma
    set: {registration.update_sigma_tolerance: 0}
objects:
  - milk_box_blue
  - soup_can
  - spray_bottle
  - cereal_box
  - {label: cracker_box, object: "mesh:${AOM_SHARED_DATA:-../shared/data}/ycb/cracker_box/textured.obj", set: {world.mass: 0.411}}
  - {label: sugar_box, object: "mesh:${AOM_SHARED_DATA:-../shared/data}/ycb/sugar_box/textured.obj", set: {world.mass: 0.514}}
  - {label: tomato_soup_can, object: "mesh:${AOM_SHARED_DATA:-../shared/data}/ycb/tomato_soup_can/textured.obj", set: {world.mass: 0.349}}
  - {label: mustard_bottle, object: "mesh:${AOM_SHARED_DATA:-../shared/data}/ycb/mustard_bottle/textured.obj", set: {world.mass: 0.603}}
  - {label: wood_block, object: "mesh:${AOM_SHARED_DATA:-../shared/data}/ycb/wood_block/textured.obj", set: {world.mass: 0.729}}
  - {label: rubiks_cube, object: "mesh:${AOM_SHARED_DATA:-../shared/data}/ycb/rubiks_cube/textured.obj", set: {world.mass: 0.094}}
  - {label: tuna_fish_can, object: "mesh:${AOM_SHARED_DATA:-../shared/data}/ycb/tuna_fish_can/textured.obj", set: {world.mass: 0.171}}
  - {label: bowl, object: "mesh:${AOM_SHARED_DATA:-../shared/data}/ycb/bowl/textured.obj", set: {world.mass: 0.147}}
  - {label: large_clamp, object: "mesh:${AOM_SHARED_DATA:-../shared/data}/ycb/large_clamp/textured.obj", set: {world.mass: 0.125}}
seeds: {from: 1, to: 3}
time_limit: 15m
metrics: [complete, completeness_3mm, fscore_3mm, accuracy_mm, loops, frames, wall_s, compute_s]
