# The default modelling job, embedded in the aom binary (`aom run` with no CONFIG).
#
# The simulated world: MuJoCo physics with a floating parallel-jaw gripper, the
# milk box of the method's Table 1 (128 x 257 x 119 mm), a Kinect v1 rendered by
# Embree with its noise model, and Barrett WAM reach limits. The other slots hold
# the method's plugin choices; `aom plugins` lists the alternatives and
# `aom plugins NAME` their parameters, `aom plugins pipeline` the loop settings.
seed: 7
run: {name: default}

world:
  plugin: mujoco_world
  object: milk_box_blue
  paper_sheets: 5
camera:
  plugin: sim_kinect_v1
  world: world
  distance: 0.8
  elevation_deg: 35
  noise: kinect_v1
arm:
  plugin: sim_arm
  world: world
segmenter: {plugin: table_cluster}
# ASIFT describes its 6 horizontal views first and all 43 only for a pair left below 30 inliers
# (roll_span_deg, more_views_below_inliers); the object configs describe every view at once.
features: {plugin: asift}
registration: {plugin: icp_color_point_to_plane}
loop_optimizer: {plugin: virtual_mate}
push_planner: {plugin: leftmost_edge, arm: arm}
grasp_evaluator: {plugin: parallel_jaw}
stability_checker: {plugin: obb_center}
task_scorer: {plugin: product}
mesher: {plugin: cgal_poisson}
