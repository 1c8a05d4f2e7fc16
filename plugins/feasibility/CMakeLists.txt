# Feasibility of a support change S1S2: can the gripper hold the object through
# S1 (parallel_jaw), and can it stand on S2 (obb_center, support_polygon)?
# CGAL gives the 2-D convex hulls (header-only here; gmp/mpfr come with it).
find_package(CGAL 5.5 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

aom_add_plugin(aom_feasibility
  SOURCES feasibility_support.cpp parallel_jaw.cpp obb_center.cpp support_polygon.cpp
  LINK_LIBRARIES Eigen3::Eigen CGAL::CGAL)
