# The Franka Panda of ../shared/data (tests run from the source folder).
arm:
  plugin: mjcf_arm
  world: world
  model: ${AOM_SHARED_DATA:-../shared/data}/robots/franka_sim/franka_panda.xml
world: {plugin: mujoco_world}
