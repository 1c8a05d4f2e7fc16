# The default modelling job, embedded in the aom binary (`aom run` with no CONFIG).
#
# The simulated world is real: MuJoCo physics with a floating parallel-jaw
# gripper, the milk box of the method's Table 1 (128 x 257 x 119 mm), a Kinect v1
# rendered by Embree with its noise model, and Barrett WAM reach limits.
# Perception, planning and the modelling pipeline are not in yet: until they
# land, the other slots hold the deterministic test doubles of plugins/fixtures,
# and `aom run` constructs and configures everything, writes the run folder and
# stops, saying that the pipeline is not there yet.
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
segmenter: {plugin: fixture_segmenter}
features: {plugin: fixture_features}
registration: {plugin: fixture_registration}
loop_optimizer: {plugin: fixture_loop_optimizer}
push_planner: {plugin: fixture_push_planner}
grasp_evaluator: {plugin: fixture_grasp_evaluator, max_opening: 0.15}
stability_checker: {plugin: fixture_stability_checker}
task_scorer: {plugin: fixture_task_scorer}
mesher: {plugin: fixture_mesher}
