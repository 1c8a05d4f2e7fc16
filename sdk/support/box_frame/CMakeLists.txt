# aom_box_frame (aom::box_frame): the model in its OBB's frame, the points near
# a side, 2-D convex hulls and margins; what the grasp evaluators and the
# stability checkers judge a support change on. CGAL (header-only here) gives
# the hulls, inside the library.
find_package(CGAL 5.5 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(aom_box_frame STATIC src/box_frame.cpp)
add_library(aom::box_frame ALIAS aom_box_frame)
set_target_properties(aom_box_frame PROPERTIES EXPORT_NAME box_frame POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(aom_box_frame PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(aom_box_frame PUBLIC aom::sdk PRIVATE CGAL::CGAL)

install(DIRECTORY include/aom DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT sdk)
install(TARGETS aom_box_frame EXPORT aomBoxFrameTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT sdk)
install(EXPORT aomBoxFrameTargets NAMESPACE aom:: DESTINATION ${AOM_CMAKE_INSTALL_DIR} COMPONENT sdk)
