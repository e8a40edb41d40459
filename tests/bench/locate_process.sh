#!/usr/bin/env bash
# Times the whole `eocal locate` process (read, locate every target with its
# covariance and consistency test, write) and reports its peak memory, on
# 10^4 to 10^6 sightings of a hundred each (make_bench_calibration
# --tie-targets: one orbit per target), with a calibration that has a
# covariance (solved here from examples/flight) and today's noise.
#
#   bash tests/bench/locate_process.sh [BUILD_DIR] [WORK_DIR]
set -euo pipefail
build=${1:-build}
work=${2:-$(mktemp -d)}
eocal="$build/apps/eocal"
root="$(dirname "$0")/../.."
"$eocal" calibrate --measurements "$root/examples/flight/measurements.csv" \
  --control-points "$root/examples/flight/control_points.csv" -o "$work/calibration.yaml" >/dev/null

printf '%-9s %-8s %-8s %-8s %s\n' sightings run wall_s user_s peak_rss_MiB
for n in 10000 100000 1000000; do
  mkdir -p "$work/l$n"
  "$build/tests/bench/make_bench_calibration" "$n" "$work/l$n" --tie-targets
  : >"$work/walls"
  for run in 1 2 3 4 5; do
    rm -f "$work/l$n/located.csv"
    /usr/bin/time -f '%e %U %M' -o "$work/time" \
      "$eocal" locate --measurements "$work/l$n/measurements.csv" --calibration "$work/calibration.yaml" \
      --noise "$root/examples/noise_modern.yaml" -o "$work/l$n/located.csv" >/dev/null
    read -r wall user kib <"$work/time"
    echo "$wall" >>"$work/walls"
    awk -v n="$n" -v r="$run" -v w="$wall" -v u="$user" -v k="$kib" \
      'BEGIN { printf "%-9d %-8d %-8.2f %-8.2f %.0f\n", n, r, w, u, k / 1024 }'
  done
  echo "$n median $(sort -n "$work/walls" | sed -n 3p) s"
  rm -rf "$work/l$n" "$work/walls" "$work/time"
done
