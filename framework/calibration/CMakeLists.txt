# aom_calibration: the camera's pose in the table frame from a ChArUco board or landmark sheets
# (`aom calibrate`). Needs OpenCV's aruco module (libopencv-contrib-dev).
find_package(OpenCV 4 QUIET COMPONENTS core imgproc imgcodecs calib3d aruco)
find_package(yaml-cpp REQUIRED)
if(NOT TARGET opencv_aruco)
  message(STATUS "aom calibrate: OpenCV aruco not found (install libopencv-contrib-dev): the command is left out")
  return()
endif()
add_library(aom_calibration STATIC src/charuco.cpp src/sheet_layout.cpp src/sheets.cpp)
target_include_directories(aom_calibration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aom_calibration PUBLIC aom::sdk PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d
                      opencv_aruco yaml-cpp)
set_target_properties(aom_calibration PROPERTIES POSITION_INDEPENDENT_CODE ON)
