#!/usr/bin/env bash
# Times `eocal geolocate` file to file and reports its peak memory, for
# 10^4, 10^5 and 10^6 rows: the rate should be flat (past a fixed ~40 ms of
# start-up and page faults) and the memory constant.
#
#   bash tests/bench/geolocate_file.sh [BUILD_DIR] [WORK_DIR] [--uncertainty]
#
# --uncertainty: with the five sigma, CE90 and LE90 columns, under a
# calibration that has a covariance (solved here from examples/flight).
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
  rm -f "$work/m$rows.csv" "$work/t$rows.csv" "$work/walls" "$work/time"
done
