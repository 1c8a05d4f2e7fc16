#!/usr/bin/env bash
# Installs aom to a temporary prefix, copies examples/ out of the tree, builds
# it there as its own CMake project against the installed SDK, and loads the
# result with the installed aom through AOM_PLUGIN_PATH.
set -euo pipefail
build_dir="$1"
examples_dir="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"

fail() { echo "FAIL: $*" >&2; exit 1; }
generator=()
command -v ninja > /dev/null && generator=(-G Ninja)

cmake --install "$build_dir" --prefix "$prefix" > "$work/install.log"
[[ -f "$prefix/lib/cmake/aom/aomConfig.cmake" ]] || fail "aomConfig.cmake not installed"
[[ -f "$prefix/include/aom/plugin.hpp" ]] || fail "SDK headers not installed"
[[ -x "$prefix/bin/aom" ]] || fail "aom not installed"
[[ -f "$prefix/include/aom/recording/recording.hpp" && -f "$prefix/include/aom/depth_camera/depth_camera.hpp" ]] \
  || fail "the support libraries' headers (support/*/include) not installed"

# A camera plugin out of the tree on the support libraries: find_package's
# components, their headers and (through --no-undefined) their libraries.
mkdir -p "$work/support_user"
cat > "$work/support_user/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.20)
project(support_user LANGUAGES CXX)
find_package(aom 0.1 REQUIRED COMPONENTS recording depth_camera)
aom_add_plugin(support_user SOURCES support_user.cpp LINK_LIBRARIES aom::depth_camera aom::recording NO_INSTALL)
CMAKE
cat > "$work/support_user/support_user.cpp" <<'CPP'
#include <aom/depth_camera/depth_camera.hpp>
#include <aom/recording/recording.hpp>

namespace {
class DumpCamera final : public aom::depth_camera::DepthCamera {
 public:
  static constexpr const char* kSummary = "replays a raw dump";
  static aom::ParamSchema parameters() {
    aom::ParamSchema s;
    declareSharedParams(s, {"the dump", "its byte order", "longest wait"});
    return s;
  }

 protected:
  aom::Intrinsics onConfigureDevice(const aom::Params&, const aom::depth_camera::RawDump::Frame* first) override {
    if (first == nullptr) throw aom::ConfigError("raw_dump", "this camera has no device; give raw_dump");
    return aom::recording::readCameraFile(rawDump()->folder() + "/camera.yaml").intrinsics.value();
  }
  void captureFromDevice(aom::RgbdFrame&) override {}
  std::vector<float> dumpDepthToMetres(const std::vector<std::uint16_t>& samples) const override {
    return aom::depth_camera::depthUnitsToMetres(samples.data(), samples.size(), 1e-3, 65535);
  }
};
}  // namespace

AOM_PLUGIN(camera, DumpCamera, "support_user_camera")
CPP
cmake -S "$work/support_user" -B "$work/support_user-build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$prefix" > "$work/support_configure.log" 2>&1 \
  || { cat "$work/support_configure.log"; fail "find_package(aom COMPONENTS recording depth_camera) fails on the installed prefix"; }
cmake --build "$work/support_user-build" > "$work/support_build.log" 2>&1 \
  || { cat "$work/support_build.log"; fail "a plugin on aom::depth_camera and aom::recording does not build"; }

cp -r "$examples_dir" "$work/examples"
cmake -S "$work/examples" -B "$work/examples-build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON > "$work/configure.log" \
  || { cat "$work/configure.log"; fail "examples/ does not configure against the installed SDK"; }
cmake --build "$work/examples-build" > "$work/build.log" || { cat "$work/build.log"; fail "examples/ does not build"; }
source_root=$(cd "$examples_dir/.." && pwd)
if grep -q "$source_root/sdk" "$work/examples-build/compile_commands.json"; then
  fail "the example build reached into the source tree's sdk/"
fi
plugin_dir=$(dirname "$(find "$work/examples-build" -name 'libaom_example_logging_arm.so' | head -n1)")
[[ -n "$plugin_dir" && "$plugin_dir" != "." ]] || fail "no libaom_example_logging_arm.so was built"

# The installed aom without AOM_PLUGIN_PATH sees the installed plugins only.
listing=$(env -u AOM_PLUGIN_PATH "$prefix/bin/aom" plugins)
grep -qE "^fixture_camera +camera +.*$prefix/lib/aom/plugins/" <<< "$listing" || fail "installed fixtures not found: $listing"
if grep -q "^logging_arm " <<< "$listing"; then fail "logging_arm found without AOM_PLUGIN_PATH"; fi

# Through AOM_PLUGIN_PATH it finds the out-of-tree example.
listing=$(AOM_PLUGIN_PATH="$plugin_dir" "$prefix/bin/aom" plugins)
grep -qE "^logging_arm +arm +1\.0\.0 +$plugin_dir/libaom_example_logging_arm.so" <<< "$listing" \
  || fail "logging_arm not listed from $plugin_dir: $listing"
AOM_PLUGIN_PATH="$plugin_dir" "$prefix/bin/aom" plugins logging_arm | grep -qE "^reach +real +0\.85 +m +\[0\.1, 3\] m" \
  || fail "logging_arm parameter table wrong"

# And a run configures it: the example writes its motion log into the run folder.
printf 'arm: {plugin: logging_arm, reach: 1.5}\n' > "$work/arm.yaml"
AOM_PLUGIN_PATH="$plugin_dir" "$prefix/bin/aom" run --dry-run "$work/arm.yaml" --out "$work/run" 2> "$work/run.log" \
  || { cat "$work/run.log"; fail "aom run with the example failed"; }
[[ "$(head -n1 "$work/run/arm_motions.csv")" == "action,x,y,z,dx,dy,dz,distance_m,task" ]] || fail "no motion log written"
echo "out-of-tree example built against $prefix and loaded from $plugin_dir"
