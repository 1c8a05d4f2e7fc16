# A short simulated run for the recording and replay tests: the default scene,
# a third of a turn per loop, ORB keypoints, a 6 mm map and no meshing (~10 s).
seed: 7
run: {name: short}
pipeline: {map_voxel: 0.006, loop_degrees: 120, max_loops: 2}

world: {plugin: mujoco_world, object: milk_box_blue, paper_sheets: 5}
camera: {plugin: sim_kinect_v1, world: world, distance: 0.8, elevation_deg: 35, noise: kinect_v1}
arm: {plugin: sim_arm, world: world}
segmenter: {plugin: table_cluster}
features: {plugin: orb}
registration: {plugin: icp_color_point_to_plane}
loop_optimizer: {plugin: virtual_mate}
push_planner: {plugin: leftmost_edge, arm: arm}
grasp_evaluator: {plugin: parallel_jaw}
stability_checker: {plugin: obb_center}
task_scorer: {plugin: product}
