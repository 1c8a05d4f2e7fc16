# The simulated world: MuJoCo physics, an Embree-rendered Kinect v1 and a
# floating parallel-jaw gripper with Barrett WAM reachability.
# aom_sim_core holds the pieces (objects, kinematics, sensor model, renderer,
# MuJoCo scene) so that tests link them directly; the plugin library wraps them.
find_package(mujoco 2.2 REQUIRED)
find_package(embree 3 REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)

# The arms' verdicts from the hand's own sensors (outcome/): built on its own
# with no include path into this folder, so the physics and with it the
# object's pose and speed cannot be reached from them (test
# sim.ArmOutcomeUsesNoObjectState checks the arms' sources too).
add_library(aom_sim_outcome STATIC outcome/arm_sensors.cpp)
set_target_properties(aom_sim_outcome PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

add_library(aom_sim_core STATIC
  objects_generated.cpp
  objects_builder.cpp
  objects_paint.cpp
  objects_image.cpp
  mesh_io.cpp
  mesh_obj.cpp
  mesh_ply.cpp
  mesh_stl.cpp
  wam_kinematics.cpp
  decor.cpp
  physics.cpp
  mjcf_compose.cpp
  manipulation_plans.cpp
  robot_controller.cpp
  renderer.cpp)
target_include_directories(aom_sim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(aom_sim_core
  PUBLIC aom::sdk aom_sim_outcome
  PRIVATE mujoco::mujoco embree ${orocos_kdl_LIBRARIES} opencv_core opencv_imgproc opencv_imgcodecs)
# The ChArUco board on the table (calibration_board) needs OpenCV's aruco (libopencv-contrib-dev).
find_package(OpenCV 4 QUIET COMPONENTS aruco)
if(TARGET opencv_aruco)
  target_link_libraries(aom_sim_core PRIVATE opencv_aruco)
  target_compile_definitions(aom_sim_core PRIVATE AOM_SIM_HAVE_ARUCO)
else()
  message(STATUS "aom_sim: OpenCV aruco not found (libopencv-contrib-dev): mujoco_world has no calibration board")
endif()
set_target_properties(aom_sim_core PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# The plugins: mujoco_world, sim_kinect_v1, sim_arm, mjcf_arm.
aom_add_plugin(aom_sim SOURCES world_plugin.cpp camera_plugin.cpp arm_plugin.cpp mjcf_arm.cpp support_change.cpp
  LINK_LIBRARIES aom_sim_core)
