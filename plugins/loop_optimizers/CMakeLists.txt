# Loop optimisers: globally consistent poses for the frames of one rotation
# loop from their pairwise alignments.
#   virtual_mate  Pulli's multiview relaxation on the edges' point pairs (Eigen only)
#   pose_graph    SE(3) pose graph in Ceres with robust loop closures
find_package(Ceres 2.1 REQUIRED)

aom_add_plugin(aom_loop_optimizers
  SOURCES loop_support.cpp virtual_mate.cpp pose_graph.cpp chained.cpp
  LINK_LIBRARIES Eigen3::Eigen Ceres::ceres)
