# The default modelling job, embedded in the aom binary (`aom run` with no CONFIG).
#
# Status: the foundation is in; the simulated world (MuJoCo + Embree Kinect),
# perception, planning and the modelling pipeline are not yet. Until they land,
# every slot below is filled by the deterministic test doubles of
# plugins/fixtures, and `aom run` constructs and configures them, writes the run
# folder and stops, saying that the pipeline is not there yet.
seed: 7
run: {name: default}

world: {plugin: fixture_world, box_extents: [0.128, 0.257, 0.119]}
camera: {plugin: fixture_camera, world: world}
arm: {plugin: fixture_arm}
segmenter: {plugin: fixture_segmenter}
features: {plugin: fixture_features}
registration: {plugin: fixture_registration}
loop_optimizer: {plugin: fixture_loop_optimizer}
push_planner: {plugin: fixture_push_planner}
grasp_evaluator: {plugin: fixture_grasp_evaluator, max_opening: 0.15}
stability_checker: {plugin: fixture_stability_checker}
task_scorer: {plugin: fixture_task_scorer}
mesher: {plugin: fixture_mesher}
