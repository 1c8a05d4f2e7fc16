# push_planners: where to push the object next so that it turns (Eigen only).
aom_add_plugin(aom_push_planners SOURCES leftmost_edge.cpp push_scale.cpp round_footprint.cpp)
