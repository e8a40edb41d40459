#!/usr/bin/env bash
# Times the whole `eocal sightings` process and reports its peak memory: a
# 200 Hz SBET (make_bench_trajectory) joined with events spread over it.
# The issue's target: a 3-hour SBET (2.16 M records, 294 MB) with 10^6
# events in at most 10 s and 256 MiB.
#
#   bash tests/bench/sightings_process.sh [BUILD_DIR] [WORK_DIR]
set -euo pipefail
build=${1:-build}
work=${2:-$(mktemp -d)}
eocal="$build/apps/eocal"
printf '%-9s %-8s %-6s %-8s %-8s %s\n' records events run wall_s user_s peak_rss_MiB
for size in "216000 100000" "2160000 1000000"; do
  read -r records events <<<"$size"
  "$build/tests/bench/make_bench_trajectory" "$records" "$events" "$work/t.out" "$work/e.csv"
  : >"$work/walls"
  for run in 1 2 3; do
    rm -f "$work/m.csv"
    /usr/bin/time -f '%e %U %M' -o "$work/time" \
      "$eocal" sightings --trajectory "$work/t.out" --events "$work/e.csv" -o "$work/m.csv" >/dev/null
    read -r wall user kib <"$work/time"
    echo "$wall" >>"$work/walls"
    awk -v r="$records" -v e="$events" -v run="$run" -v w="$wall" -v u="$user" -v k="$kib" \
      'BEGIN { printf "%-9d %-8d %-6d %-8.2f %-8.2f %.1f\n", r, e, run, w, u, k / 1024 }'
  done
  echo "$records $events median $(sort -n "$work/walls" | sed -n 2p) s"
  rm -f "$work/t.out" "$work/e.csv" "$work/m.csv" "$work/walls" "$work/time"
done
