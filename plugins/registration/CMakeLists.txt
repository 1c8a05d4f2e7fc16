# The registration plugins: icp_color_point_to_plane (the method's),
# colored_icp (Park et al. 2017), and thin PCL adapters pcl_icp and pcl_gicp.
# PCL is included by pcl_adapters.cpp only: its registration headers cost
# ~30 s per translation unit, the rest (own kd-tree, clouds, Gauss-Newton)
# needs Eigen alone. The helpers are an object library so that their objects
# are compiled once.
find_package(PCL 1.13 REQUIRED COMPONENTS common registration features kdtree search filters)

add_library(aom_registration_core OBJECT kdtree.cpp cloud_ops.cpp icp_math.cpp levels.cpp)
target_link_libraries(aom_registration_core PRIVATE aom::sdk)
set_target_properties(aom_registration_core PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

aom_add_plugin(aom_registration
  SOURCES icp_color_point_to_plane.cpp colored_icp.cpp pcl_adapters.cpp $<TARGET_OBJECTS:aom_registration_core>
  LINK_LIBRARIES ${PCL_LIBRARIES})
target_include_directories(aom_registration SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(aom_registration PRIVATE ${PCL_DEFINITIONS})
# GCC 12 reports Eigen's unaligned 4-float loads of 3-vectors inside PCL's SVD
# estimation as out of bounds (a false positive of -Warray-bounds on inlined
# SSE code); nothing of ours is affected.
set_source_files_properties(pcl_adapters.cpp PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)
