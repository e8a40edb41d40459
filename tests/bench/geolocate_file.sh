#!/usr/bin/env bash
# Times `eocal geolocate` file to file and reports its peak memory, for
# 10^4, 10^5 and 10^6 rows: the rate should be flat (past a fixed ~40 ms of
# start-up and page faults) and the memory constant.
#
#   bash tests/bench/geolocate_file.sh [BUILD_DIR] [WORK_DIR] [--uncertainty | --peer]
#
# --uncertainty: with the five sigma, CE90 and LE90 columns, under a
# calibration that has a covariance (solved here from examples/flight).
# --peer: after eocal's runs at 10^6 rows, the same job in pandas + numpy +
# pyproj (geolocate_peer.py; Debian: python3-pandas python3-pyproj), timed
# once in the same run, and the two outputs' targets compared (they must
# agree within 1 mm).
#
# BUILD_DIR defaults to build/, WORK_DIR to a fresh temporary folder (the
# 10^6-row input and output take about 430 MB there). Each size runs five
# times and the median is printed last; the output is removed before each run so that every run writes a
# new file (replacing an existing one also costs unlinking its blocks).
set -euo pipefail
build=${1:-build}
work=${2:-$(mktemp -d)}
eocal="$build/apps/eocal"
make_rows="$build/tests/bench/make_bench_measurements"
calibration="$(dirname "$0")/../../examples/flight/calibration_truth.yaml"
mode=${3:-}
extra=()
peer_python=/usr/bin/python3
if [[ "$mode" == "--peer" ]] && ! "$peer_python" -c 'import pandas, numpy, pyproj' 2>/dev/null; then
  echo "--peer needs pandas, numpy and pyproj for $peer_python (apt-get install python3-pandas python3-pyproj)" >&2
  exit 2
fi
if [[ "$mode" == "--uncertainty" ]]; then
  flight="$(dirname "$0")/../../examples/flight"
  "$eocal" calibrate --measurements "$flight/measurements.csv" --control-points "$flight/control_points.csv" \
    -o "$work/calibration.yaml" >/dev/null
  calibration="$work/calibration.yaml"
  extra=(--uncertainty)
fi

printf '%-9s %-8s %-10s %-14s %s\n' rows run wall_s rows_per_s peak_rss_MiB
for rows in 10000 100000 1000000; do
  "$make_rows" "$rows" "$work/m$rows.csv"
  : >"$work/walls"
  for run in 1 2 3 4 5; do
    rm -f "$work/t$rows.csv"
    /usr/bin/time -f '%e %M' -o "$work/time" \
      "$eocal" geolocate --measurements "$work/m$rows.csv" --calibration "$calibration" \
      -o "$work/t$rows.csv" "${extra[@]}" >/dev/null
    read -r wall kib <"$work/time"
    echo "$wall" >>"$work/walls"
    awk -v r="$rows" -v run="$run" -v w="$wall" -v k="$kib" \
      'BEGIN { printf "%-9d %-8d %-10.2f %-14.0f %.1f\n", r, run, w, (w > 0 ? r / w : 0), k / 1024 }'
  done
  median=$(sort -n "$work/walls" | sed -n 3p)
  awk -v r="$rows" -v w="$median" \
    'BEGIN { printf "%-9d %-8s %-10.2f %-14.0f\n", r, "median", w, (w > 0 ? r / w : 0) }'
  if [[ "$mode" == "--peer" && "$rows" == 1000000 ]]; then
    rm -f "$work/p$rows.csv"
    /usr/bin/time -f '%e %M' -o "$work/time" \
      "$peer_python" "$(dirname "$0")/geolocate_peer.py" "$work/m$rows.csv" "$calibration" "$work/p$rows.csv"
    read -r wall kib <"$work/time"
    awk -v r="$rows" -v w="$wall" -v k="$kib" \
      'BEGIN { printf "%-9d %-8s %-10.2f %-14.0f %.1f\n", r, "peer", w, (w > 0 ? r / w : 0), k / 1024 }'
    "$peer_python" - "$work/t$rows.csv" "$work/p$rows.csv" <<'CHECK'
import sys
import numpy as np
import pandas as pd
import pyproj
# Both files' targets in ECEF: they must agree within 1 mm.
ecef = pyproj.Transformer.from_crs("EPSG:4979", "EPSG:4978", always_xy=True)
xyz = []
for path in sys.argv[1:]:
    f = pd.read_csv(path, usecols=["target_lat_deg", "target_lon_deg", "target_height_m"], float_precision="round_trip")
    xyz.append(np.stack(ecef.transform(f.target_lon_deg.values, f.target_lat_deg.values, f.target_height_m.values)))
worst = np.abs(xyz[0] - xyz[1]).max()
print(f"eocal and the peer place every target within {worst:.2e} m of each other")
sys.exit(0 if worst < 1e-3 else 1)
CHECK
    rm -f "$work/p$rows.csv"
  fi
  rm -f "$work/m$rows.csv" "$work/t$rows.csv" "$work/walls" "$work/time"
done
