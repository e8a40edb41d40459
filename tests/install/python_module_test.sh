#!/usr/bin/env bash
# Installs eocal from BUILD_DIR into a fresh prefix and imports the Python
# module from it alone, in a fresh interpreter started outside the source
# and build trees: the package and its compiled part are installed where
# the interpreter looks under that prefix, and they work (one geolocation,
# checked against the installed program's).
#   python_module_test.sh BUILD_DIR SOURCE_DIR PYTHON SITE_DIR
set -euo pipefail
build=$1 source=$2 python=$3 site=$4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
test -f "$work/prefix/$site/eocal/__init__.py"
test -f "$work/prefix/$site/eocal/__init__.pyi"
cd "$work"
printf '%s\n' "lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,gimbal_azimuth_deg,gimbal_pitch_deg,range_m" \
  "44.975,124.58,3155,0,1.5,92,98,44,4200" >m.csv
"$work/prefix/bin/eocal" geolocate --measurements m.csv -o t.csv >/dev/null
env -i PATH=/usr/bin:/bin PYTHONPATH="$work/prefix/$site" "$python" -s -c "
import sys, eocal
assert eocal.__file__.startswith('$work/prefix/'), eocal.__file__
r = eocal.geolocate(eocal.read_measurements('m.csv'))
row = open('t.csv').read().splitlines()[1].split(',')
assert [float(v) for v in row[9:12]] == [r[c][0] for c in ('target_lat_deg', 'target_lon_deg', 'target_height_m')], row
print('imported', eocal.__file__)
" 2>&1 | tee "$work/out"
grep -q imported "$work/out"
