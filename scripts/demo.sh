#!/usr/bin/env bash
# The main job on the bundled example flight (examples/flight/): calibrate
# the five installation angles with route L4 held out, validate the result on
# L4 alone, and geo-locate every sighting with it. Outputs go to out/.
#   bash scripts/demo.sh
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/build.sh" >/dev/null
eocal="$root/build/apps/eocal"
data="$root/examples/flight"
out="$root/out"
mkdir -p "$out"

echo "== calibrate on L1-L3, L4 held out =="
"$eocal" calibrate --measurements "$data/measurements.csv" \
  --control-points "$data/control_points.csv" --holdout-routes L4 \
  -o "$out/calibration.yaml"

echo
echo "== validate on the held-out route L4 only =="
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "route") r = i; print; next }
         $r == "L4"' "$data/measurements.csv" >"$out/measurements_L4.csv"
"$eocal" validate --measurements "$out/measurements_L4.csv" \
  --control-points "$data/control_points.csv" --calibration "$out/calibration.yaml" \
  --json "$out/validation_L4.json"
echo "(the flight was made with pos_yaw 0.206, pos_pitch -0.198, pos_roll -0.098,"
echo " gimbal_azimuth 0.061, gimbal_pitch 0.097 deg: see examples/README.md)"

echo
echo "== geolocate every sighting with the calibration =="
"$eocal" geolocate --measurements "$data/measurements.csv" \
  --control-points "$data/control_points.csv" --calibration "$out/calibration.yaml" \
  -o "$out/targets.csv"
echo
echo "outputs: $out/calibration.yaml, $out/validation_L4.json, $out/targets.csv"
