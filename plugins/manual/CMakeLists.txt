# manual: a person in the loop instead of (or before) a robot arm.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(aom_manual_core STATIC manual_instructions.cpp)
target_include_directories(aom_manual_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aom_manual_core PUBLIC aom::sdk)
set_target_properties(aom_manual_core PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
aom_add_plugin(aom_manual SOURCES manual_arm.cpp
  LINK_LIBRARIES aom_manual_core opencv_core opencv_imgproc opencv_imgcodecs)
