#!/usr/bin/env bash
# Renders both reports in headless Chromium as a person would open them:
# fails on any script error or a chart that did not draw, on anything the
# page would fetch from a network, and if it does not print; saves PNG
# screenshots beside the build.
#   headless_chromium_test.sh EOCAL SOURCE_DIR OUTPUT_DIR
set -euo pipefail
eocal=$1
source=$2
out=$3
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$eocal" simulate "$source/examples/paper_flight.yaml" -o "$work/flight" >/dev/null
"$eocal" report --measurements "$work/flight/measurements.csv" \
  --control-points "$work/flight/control_points.csv" --holdout-routes L4,L5 -o "$out/report.html" >/dev/null
"$eocal" montecarlo "$source/examples/paper_flight.yaml" --trials 50 --report "$out/montecarlo.html" >/dev/null

chromium_run() {  # page, extra flags...
  local page=$1
  shift
  rm -rf "$work/profile"
  timeout 120 chromium --headless --no-sandbox --disable-gpu --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$work/profile" --enable-logging=stderr --v=0 "$@" "file://$page"
}

for name in report montecarlo; do
  page="$out/$name.html"
  # One file: nothing is fetched (SVG namespaces are names, not fetches).
  if grep -Eq '(src|href)="(https?:)?//' "$page"; then
    echo "FAIL: $name.html refers to something it would fetch" >&2
    exit 1
  fi
  chromium_run "$page" --dump-dom >"$work/$name.dom" 2>"$work/$name.log"
  if grep -q 'Uncaught' "$work/$name.log" || grep -q 'data-script-errors' "$work/$name.dom"; then
    echo "FAIL: script error in $name.html" >&2
    grep -E 'Uncaught|CONSOLE' "$work/$name.log" >&2 || true
    exit 1
  fi
  charts=$(grep -o 'data-charts="[0-9]*/[0-9]*"' "$work/$name.dom" | head -1 | tr -dc '0-9/')
  drawn=${charts%/*}
  total=${charts#*/}
  if [[ -z "$charts" || "$total" -eq 0 || "$drawn" -ne "$total" ]]; then
    echo "FAIL: $name.html drew ${drawn:-?} of ${total:-?} charts" >&2
    exit 1
  fi
  chromium_run "$page" --window-size=1000,2400 --screenshot="$out/$name.png" >/dev/null 2>&1
  chromium_run "$page" --no-pdf-header-footer --print-to-pdf="$work/$name.pdf" >/dev/null 2>&1
  test -s "$out/$name.png"
  head -c 5 "$work/$name.pdf" | grep -q "%PDF-"  # it printed
  echo "$name.html: $drawn of $total charts drew, no script error, printed; screenshot $out/$name.png"
done
