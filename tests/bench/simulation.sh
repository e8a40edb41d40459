#!/usr/bin/env bash
# Times `eocal montecarlo` (1000 trials of paper_flight, all three
# estimators) and `eocal plan` (paper_flight), five runs each, median last.
#
#   bash tests/bench/simulation.sh [BUILD_DIR]
set -euo pipefail
build=${1:-build}
eocal="$build/apps/eocal"
examples="$(dirname "$0")/../../examples"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

run() {  # label, command...
  local label=$1
  shift
  : >"$work/walls"
  for run in 1 2 3 4 5; do
    /usr/bin/time -f '%e %M' -o "$work/time" "$@" >/dev/null
    read -r wall kib <"$work/time"
    echo "$wall" >>"$work/walls"
    awk -v l="$label" -v r="$run" -v w="$wall" -v k="$kib" 'BEGIN { printf "%-34s run %d  %6.3f s  %6.1f MiB\n", l, r, w, k / 1024 }'
  done
  printf '%-34s median %6.3f s\n' "$label" "$(sort -n "$work/walls" | sed -n 3p)"
}

run "montecarlo paper_flight x1000" "$eocal" montecarlo "$examples/paper_flight.yaml" --trials 1000
run "plan paper_flight" "$eocal" plan "$examples/paper_flight.yaml"
