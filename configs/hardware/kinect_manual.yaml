# A real Kinect v1 and a person instead of a robot arm (README, "Real hardware").
# No world: nothing is simulated and there is no ground truth to evaluate against.
#
#   aom calibrate configs/hardware/kinect_manual.yaml          # writes kinect_camera.yaml here (camera.pose_file)
#   aom run configs/hardware/kinect_manual.yaml --record       # answer ok / skip / failed for every action
#
# For an OpenNI2 camera: camera: {plugin: openni2, pose_file: openni2_camera.yaml}.
# With a robot that should carry out what the person confirms: arm.robot: robot, and
# robot: {plugin: YOUR_ARM, ...}.
seed: 7
run: {name: kinect_manual}

camera: {plugin: kinect_v1, pose_file: kinect_camera.yaml}   # relative to this file
arm: {plugin: manual, camera: camera, answers: ''}            # '' = standard input; or a FIFO (mkfifo)
segmenter: {plugin: table_cluster}
features: {plugin: asift}
registration: {plugin: icp_color_point_to_plane}
loop_optimizer: {plugin: virtual_mate}
push_planner: {plugin: leftmost_edge, arm: arm}
grasp_evaluator: {plugin: parallel_jaw}
stability_checker: {plugin: obb_center}
task_scorer: {plugin: product}
mesher: {plugin: cgal_poisson}
