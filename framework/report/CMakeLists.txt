# aom_report: pictures of the model and the run folder's report.html (OpenCV for drawing).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(aom_report STATIC src/model_views.cpp src/report_html.cpp)
target_include_directories(aom_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aom_report PUBLIC aom::sdk PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)
set_target_properties(aom_report PROPERTIES POSITION_INDEPENDENT_CODE ON)
