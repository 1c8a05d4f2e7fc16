#!/usr/bin/env bash
# The SDK headers depend on the standard library and Eigen only: no PCL,
# OpenCV, CGAL, MuJoCo or Boost include, and each header compiles on its own
# with nothing but the SDK and Eigen on the include path.
set -euo pipefail
sdk_include="$1"
status=0
if grep -rnE '#include *[<"](pcl|opencv2?|CGAL|mujoco|boost|embree3|ceres|open3d|octomap|yaml-cpp|spdlog)/' "$sdk_include"; then
  echo "SDK headers must not include the libraries above" >&2
  status=1
fi
for header in "$sdk_include"/aom/*.hpp; do
  if ! echo "#include <aom/$(basename "$header")>" | \
       ${CXX:-c++} -std=c++17 -fsyntax-only -Wall -Wextra -Werror -I "$sdk_include" -I /usr/include/eigen3 -x c++ -; then
    echo "$(basename "$header") does not compile on its own with only the SDK and Eigen" >&2
    status=1
  fi
done
exit $status
