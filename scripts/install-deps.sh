#!/usr/bin/env bash
# Installs every Debian 12 package aom needs (build, tests, benchmarks, and the
# libraries later stages use: MuJoCo, Embree, Ceres, KDL, OctoMap, Open3D;
# npm for the report viewer's three.js, chromium for the report tests).
# Skips what is present; safe to run twice. Always --no-install-recommends:
# with recommends PCL pulls in systemd, udev and network daemons.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config ccache git python3
  libeigen3-dev libyaml-cpp-dev
  libboost-filesystem-dev libboost-program-options-dev libboost-system-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev libspdlog-dev nlohmann-json3-dev zlib1g-dev
  libopencv-dev libpcl-dev libcgal-dev
  libmujoco-dev libosmesa6-dev libegl-dev libgl-dev
  libceres-dev libembree-dev libopen3d-dev liboctomap-dev liborocos-kdl-dev libtbb-dev
  libfreenect-dev libopenni2-dev libopencv-contrib-dev
  slurm-wlm munge
  chromium
)
# npm fetches three.js for the report's 3-D viewer at build time
# (framework/report/web). Debian's nodejs and npm unless an npm is there
# already (e.g. NodeSource's nodejs, which bundles npm and conflicts with
# Debian's npm package). chromium (above) runs the report tests headless.
if ! command -v npm >/dev/null; then
  PACKAGES+=(nodejs npm)
fi

missing=()
for pkg in "${PACKAGES[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$pkg")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} missing package(s): ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install-deps: not root and no sudo; install as root: apt-get install --no-install-recommends ${missing[*]}" >&2; exit 1; }
  SUDO="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
start=$(date +%s)
# Refresh the package lists only when they are absent or older than a day.
if [[ -z "$(find /var/lib/apt/lists -maxdepth 1 -name '*Packages*' -mtime -1 2>/dev/null | head -n1)" ]]; then
  $SUDO apt-get update -q
fi
if ! $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"; then
  echo "install-deps: install failed with the current package lists; refreshing them and retrying"
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
echo "install-deps: done in $(( $(date +%s) - start )) s"
