#!/usr/bin/env bash
# The main job on the bundled example flight (examples/flight/): geo-locate
# every sighting before correction and with the calibration it was made
# with, against the surveyed control points. Outputs go to out/.
#   bash scripts/demo.sh
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/build.sh" >/dev/null
eocal="$root/build/apps/eocal"
data="$root/examples/flight"
out="$root/out"
mkdir -p "$out"

echo "== before correction =="
"$eocal" geolocate --measurements "$data/measurements.csv" \
  --control-points "$data/control_points.csv" -o "$out/targets_before.csv"
echo "== with the installation errors the flight was made with =="
"$eocal" geolocate --measurements "$data/measurements.csv" \
  --control-points "$data/control_points.csv" \
  --calibration "$data/calibration_truth.yaml" -o "$out/targets_after.csv"

# A glance at the result: RMS of the 3-D error (target minus control point).
for f in before after; do
  awk -F, -v label="$f" '
    NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
    { e = $col["error_east_m"]; n = $col["error_north_m"]; u = $col["error_up_m"];
      s += e * e + n * n + u * u; k++ }
    END { printf "%-6s RMS 3-D error %.2f m over %d sightings\n", label, sqrt(s / k), k }' \
    "$out/targets_$f.csv"
done
echo "targets written to $out/targets_before.csv and $out/targets_after.csv"
