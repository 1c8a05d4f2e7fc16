# The simulated table with the ChArUco board of configs/boards/charuco_board.yaml
# lying 0.2 m in front of the milk box, seen by the simulated Kinect v1 with its
# noise model: `aom calibrate` must recover the camera's pose within 2 mm and 0.3 deg.
seed: 7
world: {plugin: mujoco_world, object: milk_box_blue, calibration_board: true}
camera: {plugin: sim_kinect_v1, world: world}
