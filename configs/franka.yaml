# The default modelling job with a Franka Panda (MuJoCo model from
# ../shared/data/robots/franka_sim) in place of the floating gripper: pushes
# and support changes are carried out by the arm, moved by IK through physics,
# and the planner's reachability and path cost come from the same model.
# Its two-finger gripper opens to 8 cm: it spans none of the milk box's sides
# (128 x 257 x 119 mm), so this run can only push; see examples/ADD_YOUR_ROBOT.md.
extends: default.yaml
run: {name: franka}

arm:
  plugin: mjcf_arm
  world: world
  model: ${AOM_SHARED_DATA:-../../shared/data}/robots/franka_sim/franka_panda.xml
  base_pose: [0.55, 0.0, 0.0, 180]   # at the far table edge, opposite the camera, facing it
  tool_site: end_effector
  tool_offset: [0, 0, 0.05]          # the finger tips, 5 cm beyond the site
  gripper_actuators: [r_gripper_finger_joint, l_gripper_finger_joint]
  max_opening: 0.08
  park: [0.3, -0.3, 0.4]
# The planner's grasp check with the Franka's fingers, not the Barrett hand's.
grasp_evaluator: {plugin: parallel_jaw, max_opening: 0.08}
