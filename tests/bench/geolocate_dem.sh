#!/usr/bin/env bash
# Times `geolocate --dem` on N angle-only sightings of a W x W GeoTIFF
# (make_bench_dem; 10,000 x 10,000 by default: 400 MB of floats, ~150 MB
# compressed), five runs, and prints the median rate and the peak memory
# (which the DEM's tile cache bounds, not its size). Its tiles are
# DEFLATE-compressed unless COMPRESSION is NONE.
#
#   bash tests/bench/geolocate_dem.sh [BUILD_DIR] [WORK_DIR] [W] [N] [track|random] [DEFLATE|NONE]
set -euo pipefail
build=${1:-build}
work=${2:-$(mktemp -d)}
w=${3:-10000}
n=${4:-1000000}
order=${5:-track}
compression=${6:-DEFLATE}
eocal="$build/apps/eocal"
mkdir -p "$work"
"$build/tests/bench/make_bench_dem" "$w" "$n" "$work/dem" "$order" "$compression"
cat "$work/dem.tif" "$work/dem.csv" > /dev/null
times=()
for run in 1 2 3 4 5; do
  rm -f "$work/targets.csv"
  start=$(date +%s.%N)
  /usr/bin/time -f "%M" -o "$work/rss" "$eocal" geolocate --measurements "$work/dem.csv" --dem "$work/dem.tif" \
    -o "$work/targets.csv" > /dev/null
  end=$(date +%s.%N)
  times+=("$(echo "$end - $start" | bc -l)")
done
median=$(printf '%s\n' "${times[@]}" | sort -g | sed -n 3p)
printf 'geolocate --dem (%s order, %s tiles): %d rows on a %d x %d DEM in %.2f s (median of 5): %.2f M rows/s, peak memory %s KiB\n' \
  "$order" "$compression" "$n" "$w" "$w" "$median" "$(echo "$n / 1000000 / $median" | bc -l)" "$(cat "$work/rss")"
