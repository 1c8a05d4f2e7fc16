# Meshers: a surface mesh from the final model points (CGAL).
#   cgal_poisson          Poisson reconstruction (oriented normals; estimated when absent), watertight
#   cgal_advancing_front  advancing-front surface through the points themselves, no normals needed
# Each CGAL algorithm is in one source file: CGAL headers compile slowly.
find_package(CGAL 5.5 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# CGALConfig adds its module folder to the path only on the first find_package
# in the whole project, so name the file.
include(${CGAL_MODULES_DIR}/CGAL_Eigen3_support.cmake)

aom_add_plugin(aom_meshers
  SOURCES address_ordered_memory.cpp mesher_support.cpp cgal_poisson.cpp cgal_advancing_front.cpp
  LINK_LIBRARIES Eigen3::Eigen CGAL::CGAL CGAL::Eigen3_support)
