#!/usr/bin/env bash
# Runs every benchmark and timed command of tests/bench and prints each
# figure beside its target, and whether it is met. Not part of ctest: a
# timing on a shared machine is a measurement, not a pass or fail, so this
# prints and exits 0 (or 1 if a benchmark itself fails to run). It takes
# about 6 minutes on two cores; the machine's speed at the time is printed
# first (BM_ModelToEcef: 7.1 M/s on a good day of the machine the figures in
# README.md come from).
#
#   bash tests/bench/targets.sh [BUILD_DIR] [WORK_DIR]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build=${1:-build}
work=${2:-$(mktemp -d)}
mkdir -p "$work"
log="$work/targets.log"
: >"$log"

# A fresh folder for one script's files.
folder() {
  mkdir -p "$work/$1"
  echo "$work/$1"
}

# Prints one row: what, the figure with its unit, the target, met or not.
# FIGURE and TARGET are numbers; WAY is "max" (at most) or "min" (at least).
row() {
  local what=$1 figure=$2 unit=$3 way=$4 target=$5
  awk -v w="$what" -v f="$figure" -v u="$unit" -v way="$way" -v t="$target" 'BEGIN {
    met = (way == "max") ? (f <= t) : (f >= t)
    printf "%-58s %12.3f %-8s %s %-10g %s\n", w, f, u, (way == "max" ? "<=" : ">="), t, (met ? "met" : "NOT MET")
  }'
}

# Prints a figure that has no target of its own (what bounds one that has).
info() {
  awk -v w="$1" -v f="$2" -v u="$3" 'BEGIN { printf "%-58s %12.3f %-8s\n", w, f, u }'
}

# A Google Benchmark's field (items_per_second or real_time) from its CSV.
gbench() {
  local binary=$1 filter=$2 field=$3
  "$build/tests/bench/$binary" --benchmark_filter="$filter" --benchmark_format=csv \
    --benchmark_repetitions=3 --benchmark_report_aggregates_only=true 2>>"$log" |
    awk -F, -v field="$field" 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
                               $1 ~ /_median"$/ { print $col[field]; exit }'
}

# The median line of a timed script: the value in COLUMN of the line whose
# first field is KEY and that says "median".
median() {
  local output=$1 key=$2 column=$3
  awk -v k="$key" -v c="$column" '$1 == k && /median/ { print $c; exit }' "$output"
}
# The largest value of COLUMN over the per-run lines whose first field is KEY.
largest() {
  local output=$1 key=$2 column=$3
  awk -v k="$key" -v c="$column" '$1 == k && !/median/ && $c + 0 > m { m = $c + 0 } END { print m + 0 }' "$output"
}

printf '%-58s %12s %-8s %s %-10s %s\n' what figure unit "" target ""
row "machine: BM_ModelToEcef (M sightings/s, one core)" \
  "$(gbench bench_model '^BM_ModelToEcef$' items_per_second | awk '{ print $1 / 1e6 }')" "M/s" min 3

bash "$here/geolocate_file.sh" "$build" "$(folder g)" >"$work/geolocate.txt" 2>>"$log"
row "geolocate 10^6 rows, file to file (median)" "$(median "$work/geolocate.txt" 1000000 4 | awk '{ print $1 / 1e6 }')" \
  "M rows/s" min 2
# What bounds it at the machine's present speed: the libraries alone, a row
# on each of two cores (bench_geolocate_row.cc), before eocal's own code and
# the kernel's copies of the files.
from_chars=$(gbench bench_geolocate_row '^BM_RowNumbersFromChars$' items_per_second)
to_chars=$(gbench bench_geolocate_row '^BM_TargetNumbersToChars$' items_per_second)
model=$(gbench bench_model '^BM_ModelToGeodetic$' items_per_second)
info "  bound: from_chars + to_chars + model, on 2 cores" \
  "$(awk -v a="$from_chars" -v b="$to_chars" -v c="$model" 'BEGIN { print 2 / (1 / a + 1 / b + 1 / c) / 1e6 }')" "M rows/s"
row "geolocate peak memory at 10^6 rows" "$(largest "$work/geolocate.txt" 1000000 5)" "MiB" max 64
bash "$here/geolocate_file.sh" "$build" "$(folder gu)" --uncertainty >"$work/geolocate_u.txt" 2>>"$log"
row "geolocate --uncertainty 10^6 rows (median)" "$(median "$work/geolocate_u.txt" 1000000 4 | awk '{ print $1 / 1e6 }')" \
  "M rows/s" min 0.5

bash "$here/locate_process.sh" "$build" "$(folder l)" >"$work/locate.txt" 2>>"$log"
row "locate 10^6 sightings of 10^4 targets (median)" "$(median "$work/locate.txt" 1000000 3)" s max 3

bash "$here/sightings_process.sh" "$build" "$(folder s)" >"$work/sightings.txt" 2>>"$log"
row "sightings, 3-h 200 Hz SBET + 10^6 events (median)" \
  "$(awk '$1 == 2160000 && /median/ { print $4 }' "$work/sightings.txt")" s max 10
row "sightings peak memory" "$(awk '$1 == 2160000 && !/median/ && $6 > m { m = $6 } END { print m }' "$work/sightings.txt")" \
  MiB max 256

row "BM_CalibrateEveryTerm, 14 terms, 260 sightings (median)" \
  "$(gbench bench_calibrate '^BM_CalibrateEveryTerm/n:260/threads:1$' real_time)" ms max 5
row "BM_CalibrateEveryTerm, 14 terms, 10^5 sightings (median)" \
  "$(gbench bench_calibrate '^BM_CalibrateEveryTerm/n:100000/threads:1$' real_time | awk '{ print $1 / 1000 }')" s max 1.5

bash "$here/calibrate_process.sh" "$build" "$(folder c)" >"$work/calibrate.txt" 2>>"$log"
row "calibrate 10^5 sightings, the process (median)" "$(median "$work/calibrate.txt" 100000 3)" s max 0.8
row "calibrate 10^6 sightings, the process (median)" "$(median "$work/calibrate.txt" 1000000 3)" s max 5
bash "$here/calibrate_process.sh" "$build" "$(folder t)" --tie-targets >"$work/tie.txt" 2>>"$log"
row "calibrate --tie-targets 10^4 sightings, 100 targets (median)" "$(median "$work/tie.txt" 10000 3)" s max 0.3
row "calibrate --tie-targets 10^6 sightings, 10^4 targets (median)" "$(median "$work/tie.txt" 1000000 3)" s max 15
row "calibrate --tie-targets 10^6: peak memory" "$(largest "$work/tie.txt" 1000000 6 | awk '{ print $1 / 1024 }')" GiB max 4
bash "$here/calibrate_process.sh" "$build" "$(folder tt)" --tie-targets-in-time-order >"$work/tie_time.txt" 2>>"$log"
row "  the same 10^6 in time order, targets interleaved (median)" "$(median "$work/tie_time.txt" 1000000 3)" s max 15
row "  in time order: peak memory" "$(largest "$work/tie_time.txt" 1000000 6 | awk '{ print $1 / 1024 }')" GiB max 4

bash "$here/correlated_process.sh" "$build" "$(folder cor)" >"$work/correlated.txt" 2>>"$log"
# The median of the rows of `noise` at `n` sightings in correlated.txt (column 4: wall, 7: peak MiB).
correlated() { awk -v n="$2" -v q="$3" -v c="$4" '$1 == n && $2 == q && $3 == "median" { print $c }' "$1"; }
info "calibrate 10^4, POS correlated in time: white solve (median)" "$(correlated "$work/correlated.txt" 10000 white 4)" s
info "calibrate 10^4, POS correlated in time (median)" "$(correlated "$work/correlated.txt" 10000 correlated 4)" s
row "calibrate 10^5, POS correlated in time (median)" "$(correlated "$work/correlated.txt" 100000 correlated 4)" s max 3
row "  10^5: over the white solve of the same file" \
  "$(awk '$1 == 100000 && $2 == "ratio" { print $4 }' "$work/correlated.txt")" x max 3
row "calibrate 10^6, POS correlated in time (median)" "$(correlated "$work/correlated.txt" 1000000 correlated 4)" s max 30
row "  10^6: peak memory" "$(correlated "$work/correlated.txt" 1000000 correlated 7 | awk '{ print $1 / 1024 }')" GiB max 2

bash "$here/simulation.sh" "$build" >"$work/simulation.txt" 2>>"$log"
row "montecarlo paper_flight --trials 1000 (median)" \
  "$(awk '/montecarlo/ && /median/ { print $(NF - 1); exit }' "$work/simulation.txt")" s max 5
row "BM_PlanPaperFlight (median)" "$(gbench bench_calibrate '^BM_PlanPaperFlight$' real_time)" ms max 10
echo "(the runs' own tables are in $work/*.txt; standard error in $log)"
