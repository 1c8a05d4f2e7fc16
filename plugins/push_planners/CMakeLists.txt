# push_planners: where to push the object next so that it turns (Eigen only).
aom_add_plugin(aom_push_planners SOURCES leftmost_edge.cpp leftmost_edge_round.cpp leftmost_edge_face.cpp
  leftmost_edge_anchor.cpp push_scale.cpp round_footprint.cpp)
