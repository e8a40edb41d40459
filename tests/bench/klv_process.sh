#!/usr/bin/env bash
# Times `eocal klv` from the page cache on raw KLV and on an MPEG-2 TS of
# the same packets (make_bench_klv), five runs each, and prints the median
# throughput of each (MB of input per second) and its peak memory.
#
#   bash tests/bench/klv_process.sh [BUILD_DIR] [WORK_DIR] [PACKETS]
#
# PACKETS defaults to 660000 (6 h of 30 Hz metadata: ~100 MB raw).
set -euo pipefail
build=${1:-build}
work=${2:-$(mktemp -d)}
packets=${3:-660000}
eocal="$build/apps/eocal"
"$build/tests/bench/make_bench_klv" "$packets" "$work/bench"
for kind in klv ts; do
  input="$work/bench.$kind"
  bytes=$(stat -c %s "$input")
  cat "$input" > /dev/null  # into the page cache
  times=()
  for run in 1 2 3 4 5; do
    rm -f "$work/packets.csv"
    start=$(date +%s.%N)
    /usr/bin/time -f "%M" -o "$work/rss" "$eocal" klv "$input" -o "$work/packets.csv" > /dev/null
    end=$(date +%s.%N)
    times+=("$(echo "$end - $start" | bc -l)")
  done
  median=$(printf '%s\n' "${times[@]}" | sort -g | sed -n 3p)
  printf '%s: %.1f MB in %.3f s (median of 5): %.0f MB/s, peak memory %s KiB\n' "$kind" \
    "$(echo "$bytes / 1000000" | bc -l)" "$median" "$(echo "$bytes / 1000000 / $median" | bc -l)" "$(cat "$work/rss")"
done
