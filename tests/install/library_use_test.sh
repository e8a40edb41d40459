#!/usr/bin/env bash
# Installs eocal from BUILD_DIR into a fresh prefix, builds
# examples/library_use against the installed package only, and runs it on
# the example calibration. Proves: the headers, the libraries and the CMake
# package are installed, and find_package(eocal) resolves their dependencies.
#   library_use_test.sh BUILD_DIR SOURCE_DIR [CXX_FLAGS]
# CXX_FLAGS: the flags eocal was built with (a sanitizer build's libraries
# need the same flags in the project that links them).
set -euo pipefail
build=$1
source=$2
flags=${3:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
test -x "$work/prefix/bin/eocal"
test -f "$work/prefix/include/eocal/geo/model.h"
test -f "$work/prefix/lib/cmake/eocal/eocalConfig.cmake"
"$work/prefix/bin/eocal" --version
cmake -S "$source/examples/library_use" -B "$work/use" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" >/dev/null
cmake --build "$work/use" >/dev/null
out=$("$work/use/geolocate_one" "$source/examples/flight/calibration_truth.yaml")
echo "$out"
# The same sighting through the installed program must give the same target.
printf '%s\n' "lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,gimbal_azimuth_deg,gimbal_pitch_deg,range_m" \
  "44.975,124.58,3155,0,1.5,92,98,44,4200" >"$work/m.csv"
"$work/prefix/bin/eocal" geolocate --measurements "$work/m.csv" \
  --calibration "$source/examples/flight/calibration_truth.yaml" -o "$work/t.csv" >/dev/null
expected=$(awk -F, 'NR == 2 { printf "target %.7f deg N, %.7f deg E, %.2f m", $10, $11, $12 }' "$work/t.csv")
if [[ "$out" != "$expected" ]]; then
  echo "library_use printed '$out', eocal geolocate gives '$expected'" >&2
  exit 1
fi
