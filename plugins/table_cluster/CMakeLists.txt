# table_cluster: the object's points above the table by Euclidean clustering (PCL).
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search features segmentation)
aom_add_plugin(aom_table_cluster SOURCES table_cluster.cpp LINK_LIBRARIES ${PCL_LIBRARIES})
target_include_directories(aom_table_cluster SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(aom_table_cluster PRIVATE ${PCL_DEFINITIONS})
