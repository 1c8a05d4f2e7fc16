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
export sdk_include
compile_alone() {
  echo "#include <aom/$(basename "$1")>" |
    ${CXX:-c++} -std=c++17 -fsyntax-only -Wall -Wextra -Wpedantic -Werror -I "$sdk_include" -I /usr/include/eigen3 -x c++ - ||
    { echo "$(basename "$1") does not compile on its own with only the SDK and Eigen" >&2; return 1; }
}
export -f compile_alone
ls "$sdk_include"/aom/*.hpp | xargs -P "$(nproc)" -I{} bash -c 'compile_alone {}' || status=1
exit $status
