#!/usr/bin/env bash
# Installs what a fresh Debian 12 machine lacks to build and test InfoFusion.
# ParaView 5.11's CMake config looks for -dev packages that paraview-dev does not pull in.
# libqt5opengl5-dev and libboost-dev: the InfoFusionWorkspace GUI plugin (Plugin/Workspace) links
# ParaView's Qt components, whose link interfaces name Qt5::OpenGL and Boost::boost.
# clang and libclang-rt-14-dev: scripts/sanitize.sh's libFuzzer targets (Testing/Fuzz).
# x11-apps: xwd, the whole-window screen captures of Gui.FirstHour (Testing/Python/gui_first_hour).
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config git
  paraview-dev python3-paraview python3-numpy
  libinsighttoolkit5-dev libgtest-dev libbenchmark-dev
  qtbase5-dev qttools5-dev libqt5svg5-dev qtxmlpatterns5-dev-tools libqt5xmlpatterns5-dev
  libqt5opengl5-dev libboost-dev
  libutfcpp-dev libglew-dev liblz4-dev libhdf5-openmpi-dev libopenmpi-dev
  libavformat-dev libavcodec-dev libswscale-dev libogg-dev libtheora-dev libnetcdf-dev
  libexpat1-dev libfreetype-dev libjpeg-dev libpng-dev libtiff-dev libxml2-dev liblzma-dev
  libdouble-conversion-dev libgl2ps-dev libgdal-dev libeigen3-dev libjsoncpp-dev
  libpugixml-dev libcgns-dev python3-dev libgl-dev libxt-dev libtbb-dev libsdl2-dev
  zlib1g-dev xvfb xauth x11-utils x11-apps libgl1-mesa-dri openmpi-bin
  clang libclang-rt-14-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "[infofusion] all ${#packages[@]} packages already installed"
  exit 0
fi
echo "[infofusion] installing ${#missing[@]} packages: ${missing[*]}"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
