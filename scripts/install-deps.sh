#!/usr/bin/env bash
# Installs the Debian packages vantage needs that are not installed yet.
# Non-interactive; uses sudo only when not root. Does nothing when all are present.
set -euo pipefail
packages=(
  cmake make g++ pkg-config
  libembree-dev libassimp-dev libeigen3-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  libnlopt-cxx-dev libtbb-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  libgtest-dev libbenchmark-dev
  libgdal-dev libproj-dev libpugixml-dev libzip-dev
  libcgal-dev libgmp-dev libmpfr-dev
  # exiv2: the photos' EXIF/XMP (audit --photos)
  libexiv2-dev
  # OMPL: only the reference of the Dubins test (tests/plan/dubins_test.cpp); optional in CMake
  libompl-dev
  # MPI: `mpirun -n K vantage audit` (coverage/mpi_world); the MPI CLI test runs mpirun -n 2
  libopenmpi-dev openmpi-bin
  # ccache: CI compiles the same sources for the Release and the sanitizer build
  ccache
  # clang-format: the style of .clang-format (`clang-format --dry-run` on what you touch)
  clang-format
  # the Python package (python/, tests/python/): pybind11, numpy and pytest for Debian's python3
  python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest
  # headless browser: the report test renders the HTML report (tests/report/html_report_test.cpp); skipped when absent
  chromium
  # three.js: inlined into every view3d.html (the 3D view, report/view3d.hpp) when it is written
  libjs-three
)
# `install-deps.sh fuzz`: the *fuzz* group as well (clang and its libFuzzer runtime), for
# `make fuzz` only; `make test` does not need it.
if [ "${1:-}" = "fuzz" ]; then
  packages+=(clang libclang-rt-dev)
fi
# `install-deps.sh qgis`: QGIS and its Python bindings (~210 MB), for the Processing provider's
# test (tests/qgis/provider_test.py, run headless by qgis_process); `make test` asks for it and
# the test skips with a message when it could not be installed.
if [ "${1:-}" = "qgis" ]; then
  packages+=(qgis python3-qgis)
fi
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "installing missing packages: ${missing[*]}"
sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
