# Grasp evaluators: can the gripper hold the object through side S1 of a
# support change (parallel_jaw)?
aom_add_plugin(aom_grasp_evaluators SOURCES parallel_jaw.cpp LINK_LIBRARIES aom::box_frame)
