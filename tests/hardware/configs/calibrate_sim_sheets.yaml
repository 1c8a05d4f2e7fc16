# The simulated table with the white sheets of configs/boards/landmark_sheets.yaml
# (five numbers each: centre x, y, yaw_deg, first side, other side; A4 0.210 x 0.297,
# A5 0.148 x 0.210) among the colourful ones, seen by the simulated Kinect v1 with
# its noise model: `aom calibrate --sheets` must recover the camera's pose within
# 2 mm and 0.3 deg. The milk box stands aside, at the table's far corner: in front
# of the sheets it hides parts of them (calibrate before the object goes on the table).
seed: 7
world:
  plugin: mujoco_world
  object: milk_box_blue
  object_start: [0.45, -0.25, 90]
  landmark_sheets: [-0.05, 0.17, 10, 0.210, 0.297,
                    -0.12, -0.17, 35, 0.148, 0.210,
                    0.22, 0.0, 100, 0.148, 0.210]
camera: {plugin: sim_kinect_v1, world: world}
