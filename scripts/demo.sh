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
echo "== today's instruments: simulate examples/modern_flight.yaml (latency, range bias, lever arm) =="
"$eocal" simulate "$root/examples/modern_flight.yaml" -o "$out/modern_flight"
modern=(--measurements "$out/modern_flight/measurements.csv"
        --control-points "$out/modern_flight/control_points.csv"
        --noise "$root/examples/noise_modern.yaml" --holdout-routes V1,V2)

echo
echo "== the paper's five angles only: a model failure (exit 1, no file); the verdict names the next command =="
"$eocal" calibrate "${modern[@]}" -o "$out/modern_five_angles.yaml" 2>/dev/null | sed -n '1,/^$/p;/^model check/,/^warnings/p' || true

echo
echo "== --estimate auto: the terms the data call for and determine, added one at a time =="
"$eocal" calibrate "${modern[@]}" --estimate auto -o "$out/modern_calibration.yaml" | sed -n '1,/^fit on/p'
"$eocal" report "${modern[@]}" --estimate auto -o "$out/modern_report.html" >/dev/null
echo "(truth: range_bias_m 1.8, lever_arm_x_m 0.45, lever_arm_z_m 0.3, time_offset_s 0.045;"
echo " the held-out 3-D RMS falls from ~3.2 m with five angles to ~0.87 m, the noise's own)"

echo
echo "== the same flight from its raw logs: a 50 Hz SBET and the gimbal and laser events =="
raw="$out/modern_raw"
"$eocal" simulate "$root/examples/modern_flight.yaml" -o "$raw" --raw --trajectory-format sbet | tail -1
"$eocal" sightings --trajectory "$raw/trajectory.sbet" --events "$raw/events.csv" -o "$raw/joined.csv"
"$eocal" calibrate --measurements "$raw/joined.csv" --control-points "$raw/control_points.csv" \
  --noise "$raw/raw_noise.yaml" --holdout-routes V1,V2 --estimate auto \
  -o "$out/modern_raw_calibration.yaml" | sed -n '1,/^  time_offset_s/p'
echo "(truth as above; the simulated POS is exact, so the held-out RMS is the gimbal's"
echo " and the laser's noise alone)"

echo
echo "== one surveyed point and twelve tie targets: simulate examples/tie_targets.yaml =="
"$eocal" simulate "$root/examples/tie_targets.yaml" -o "$out/tie_targets"
ties=(--measurements "$out/tie_targets/measurements.csv"
      --control-points "$out/tie_targets/control_points.csv"
      --noise "$root/examples/noise_modern.yaml" --holdout-routes V1 --tie-targets)
"$eocal" calibrate "${ties[@]}" --targets-out "$out/tie_targets/targets.csv" \
  -o "$out/tie_calibration.yaml" | sed -n '1,/^outliers/p;/^warnings/,$p'
"$eocal" report "${ties[@]}" -o "$out/tie_report.html" >/dev/null
echo "(truth: the five angles as above; the tie targets' true positions are in"
echo " $out/tie_targets/truth.yaml; T13, seen from one short line, is left out)"

echo
echo "== a 10 Hz flight whose POS errors wander in time: simulate examples/correlated_flight.yaml =="
"$eocal" simulate "$root/examples/correlated_flight.yaml" -o "$out/correlated_flight" | head -1
correlated=(--measurements "$out/correlated_flight/measurements.csv"
            --control-points "$out/correlated_flight/control_points.csv" --holdout-routes V1,V2)
echo "-- with a noise file that calls the POS's errors independent: a std ~5-13x too small, and the check says so"
"$eocal" calibrate "${correlated[@]}" --noise "$root/examples/noise_modern.yaml" \
  -o "$out/correlated_white.yaml" | grep -E '^  (pos_|gimbal_)|correlated in time' | cut -c1-240
echo "-- with examples/correlated_noise.yaml (the same sigmas and each column's correlation_time_s): the honest std"
"$eocal" calibrate "${correlated[@]}" --noise "$root/examples/correlated_noise.yaml" \
  -o "$out/correlated_calibration.yaml" | grep -E '^  (pos_|gimbal_)|variance factor' | head -6
echo "(truth: the five angles as above; eocal plan examples/correlated_flight.yaml shows the"
echo " std as if white beside the honest one before flying)"
echo "-- --estimate-noise: each group's sigma factor from the flight itself (1 when the file is right)"
"$eocal" calibrate "${correlated[@]}" --noise "$root/examples/correlated_noise.yaml" --estimate-noise \
  -o "$out/correlated_estimated.yaml" | sed -n '/^--estimate-noise/,/^$/p'

if [[ -d "$root/build/python/eocal" ]]; then
  echo
  echo "== the same geo-location from Python (docs/python.md): import eocal, numpy arrays in and out =="
  PYTHONPATH="$root/build/python" /usr/bin/python3 - "$out" <<'PY'
import sys

import numpy as np

import eocal

out = sys.argv[1]
m = eocal.read_measurements(f"{out}/paper_flight/measurements.csv")
targets = eocal.geolocate(m, eocal.read_calibration(f"{out}/calibration.yaml"))
written = np.genfromtxt(f"{out}/targets.csv", delimiter=",", names=True, dtype=None, encoding="utf-8")
same = all(np.array_equal(targets[c], written[c]) for c in ("target_lat_deg", "target_lon_deg", "target_height_m"))
print(f"{len(m['lat_deg'])} sightings geo-located in Python: "
      f"{'the same targets as' if same else 'NOT the same targets as'} {out}/targets.csv, to the bit")
PY
fi

echo
echo "outputs: $out/paper_flight/ (simulated flight and truth), $out/calibration.yaml,"
echo "         $out/validation_L4_L5.json, $out/targets.csv, $out/report.html (open it in a browser);"
echo "         $out/modern_flight/, $out/modern_calibration.yaml,"
echo "         $out/modern_report.html; $out/modern_raw/, $out/modern_raw_calibration.yaml;"
echo "         $out/tie_targets/, $out/tie_calibration.yaml,"
echo "         $out/tie_targets/targets.csv, $out/tie_report.html;"
echo "         $out/correlated_flight/, $out/correlated_white.yaml, $out/correlated_calibration.yaml"
