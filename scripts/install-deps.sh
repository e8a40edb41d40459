#!/usr/bin/env bash
# Installs, with apt, exactly the Debian 12 packages eocal builds and tests with.
# Idempotent: packages already present are left alone, and apt-get update runs
# only when something is missing.
set -euo pipefail

packages=(
  build-essential       # g++ 12, make
  cmake                 # >= 3.25 on Debian 12
  ninja-build           # the build tool the presets use
  pkg-config
  libeigen3-dev         # linear algebra
  libceres-dev          # nonlinear least squares (pulls glog, gflags, SuiteSparse)
  libgeographiclib-dev  # WGS-84 geodetic <-> ECEF, local east-north-up frames
  libyaml-cpp-dev       # calibration, noise and scenario files
  libcli11-dev          # the command line
  nlohmann-json3-dev    # JSON outputs
  libssl-dev            # SHA-256 of the inputs (OpenSSL libcrypto)
  libjemalloc-dev       # the eocal program's allocator (huge pages; EOCAL_JEMALLOC)
  libgdal-dev           # terrain rasters (geolocate --dem): GDAL reads and transforms them
  libavformat-dev       # MPEG-2 transport streams' KLV metadata (eocal klv), FFmpeg's demuxer
  pybind11-dev python3-dev python3-numpy python3-pytest  # the Python module and its tests
  python3-matplotlib    # examples/notebook.py (and its test): the held-out errors plotted
  libgtest-dev libgmock-dev  # unit tests
  libbenchmark-dev      # benchmarks in tests/bench/
  gnuplot-nox           # the reports' charts (SVG)
  chromium              # the reports' test: rendered headless, as a person would see them
  clang-14 libclang-rt-14-dev  # libFuzzer and the sanitizers' runtime for the fuzz targets
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  SUDO=""
  if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
  echo "install-deps: installing ${missing[*]}" >&2
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
