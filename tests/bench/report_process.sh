#!/usr/bin/env bash
# Times `eocal report` on a synthetic flight of 10^5 sightings (from
# make_bench_calibration: the five angles, Table 1 noise), reports the
# page's size, and times headless Chromium printing it, as a reader's
# browser would open it. Targets (issue 25): the report in <= 5 s and
# <= 5 MB, rendered in <= 10 s.
#
#   bash tests/bench/report_process.sh [BUILD_DIR] [WORK_DIR] [SIGHTINGS]
set -euo pipefail
build=${1:-build}
work=${2:-$(mktemp -d)}
n=${3:-100000}
eocal="$build/apps/eocal"
mkdir -p "$work/f$n"
"$build/tests/bench/make_bench_calibration" "$n" "$work/f$n" >/dev/null
printf '%-9s %-4s %-8s %-8s %-14s %s\n' sightings run wall_s user_s page_MB chromium_s
for run in 1 2 3; do
  rm -f "$work/report.html"
  /usr/bin/time -f '%e %U' -o "$work/time" "$eocal" -q report --measurements "$work/f$n/measurements.csv" \
    --control-points "$work/f$n/control_points.csv" -o "$work/report.html"
  read -r wall user <"$work/time"
  bytes=$(stat -c %s "$work/report.html")
  rm -rf "$work/profile" "$work/report.pdf"
  start=$(date +%s.%N)
  timeout 120 chromium --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking \
    --disable-component-update --disable-sync --user-data-dir="$work/profile" --no-pdf-header-footer \
    --print-to-pdf="$work/report.pdf" "file://$work/report.html" >/dev/null 2>&1
  end=$(date +%s.%N)
  test -s "$work/report.pdf"
  printf '%-9s %-4s %-8s %-8s %-14s %s\n' "$n" "$run" "$wall" "$user" \
    "$(awk -v b="$bytes" 'BEGIN { printf "%.2f", b / 1048576 }')" "$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }')"
done
