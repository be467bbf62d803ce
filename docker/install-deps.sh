#!/usr/bin/env bash
# Installs every Debian bookworm package the workspace needs to build, test and run.
# The Dockerfile runs this same script, so a bare machine and the image cannot drift apart.
set -euo pipefail

packages=(
  # toolchain and build driver
  build-essential cmake git pkg-config ca-certificates
  colcon python3-colcon-core python3-colcon-cmake python3-colcon-ros
  python3-colcon-test-result python3-colcon-defaults python3-colcon-metadata
  python3-colcon-package-selection python3-colcon-parallel-executor
  python3-colcon-recursive-crawl python3-colcon-bash python3-colcon-library-path
  python3-colcon-output python3-colcon-package-information
  # middleware: Fast DDS and its IDL generator; Cyclone DDS as the external interop peer
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  cyclonedds-dev cyclonedds-tools
  # configuration and command lines
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  # tests
  googletest libgtest-dev libgmock-dev
  # simulation, rendering, learning
  libeigen3-dev libbullet-dev liburdfdom-dev libsdformat-dev
  libosmesa6-dev libopencv-dev libtorch-dev libopenblas0-openmp
  # recording: the CRC-32 of MCAP files; DDS-Security: keystores and their checks
  zlib1g-dev libssl-dev openssl
)
# Node.js and npm: the bag test reads our MCAP files with npm's @mcap/core. Debian's
# packages unless the machine has them already (a Node.js from elsewhere ships its own npm,
# which Debian's npm package would collide with).
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)

if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then exec sudo "$0" "$@"; fi
  echo "install-deps.sh: needs root to run apt-get, and sudo is not installed" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${packages[@]}"
