#!/usr/bin/env bash
# The main job, on the paper's flight experiment (examples/paper_flight.yaml):
# simulate the flight, calibrate with the validation routes L4 and L5 held
# out, validate on them, and geo-locate every sighting with the result.
# Outputs go to out/.
#   bash scripts/demo.sh
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/build.sh" >/dev/null
eocal="$root/build/apps/eocal"
out="$root/out"
mkdir -p "$out"

echo "== simulate the paper's flight (tables 3-5) =="
"$eocal" simulate "$root/examples/paper_flight.yaml" -o "$out/paper_flight"

echo
echo "== calibrate on L1-L3 (S0), L4 and L5 held out =="
"$eocal" calibrate --measurements "$out/paper_flight/measurements.csv" \
  --control-points "$out/paper_flight/control_points.csv" --holdout-routes L4,L5 \
  -o "$out/calibration.yaml"

echo
echo "== validate on the held-out routes L4 and L5 (S1-S5) =="
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "route") r = i; print; next }
         $r == "L4" || $r == "L5"' "$out/paper_flight/measurements.csv" >"$out/validation_L4_L5.csv"
"$eocal" validate --measurements "$out/validation_L4_L5.csv" \
  --control-points "$out/paper_flight/control_points.csv" --calibration "$out/calibration.yaml" \
  --json "$out/validation_L4_L5.json"
echo "(truth, the paper's flight estimate: pos_yaw 0.206, pos_pitch -0.198, pos_roll -0.098,"
echo " gimbal_azimuth 0.061, gimbal_pitch 0.097 deg; see examples/REPRODUCTION.md)"

echo
echo "== geo-locate every sighting with the calibration =="
"$eocal" geolocate --measurements "$out/paper_flight/measurements.csv" \
  --control-points "$out/paper_flight/control_points.csv" --calibration "$out/calibration.yaml" \
  -o "$out/targets.csv"
echo
echo "== the report =="
"$eocal" report --measurements "$out/paper_flight/measurements.csv" \
  --control-points "$out/paper_flight/control_points.csv" --holdout-routes L4,L5 \
  -o "$out/report.html"
echo
echo "outputs: $out/paper_flight/ (simulated flight and truth), $out/calibration.yaml,"
echo "         $out/validation_L4_L5.json, $out/targets.csv, $out/report.html (open it in a browser)"
