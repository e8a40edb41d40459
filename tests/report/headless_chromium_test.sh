#!/usr/bin/env bash
# Renders the reports in headless Chromium as a person would open them:
# fails on any script error or a chart that did not draw, on labels that
# run into each other or are too small to read at the screen's or the
# printed width, on anything the page would fetch from a network, and if it
# does not print; saves PNG screenshots beside the build.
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
# Today's instruments with the terms --estimate auto adds, and tie targets:
# the charts the five-angle report does not have.
"$eocal" simulate "$source/examples/modern_flight.yaml" -o "$work/modern" >/dev/null
"$eocal" report --measurements "$work/modern/measurements.csv" --control-points "$work/modern/control_points.csv" \
  --noise "$source/examples/noise_modern.yaml" --holdout-routes V1,V2 --estimate auto -o "$out/modern.html" >/dev/null
"$eocal" simulate "$source/examples/tie_targets.yaml" -o "$work/ties" >/dev/null
"$eocal" report --measurements "$work/ties/measurements.csv" --control-points "$work/ties/control_points.csv" \
  --noise "$source/examples/noise_modern.yaml" --holdout-routes V1 --tie-targets -o "$out/ties.html" >/dev/null

chromium_run() {  # page, extra flags...
  local page=$1
  shift
  rm -rf "$work/profile"
  timeout 120 chromium --headless --no-sandbox --disable-gpu --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$work/profile" --enable-logging=stderr --v=0 "$@" "file://$page"
}

for name in report montecarlo modern ties; do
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
  # Legible at the screen's width and at the printed one (A4 less 15 mm
  # margins: 180 mm, ~680 CSS px): no two labels of a chart run into each
  # other, and none is smaller than 8 CSS px (6 pt in print). The page
  # measures its own labels as laid out (html_page.cc).
  for width in 1000 700; do
    chromium_run "$page" --window-size=$width,2400 --dump-dom >"$work/$name.$width.dom" 2>/dev/null
    clashes=$(grep -o 'data-label-clashes="[^"]*"' "$work/$name.$width.dom" | head -1)
    smallest=$(grep -o 'data-smallest-label-px="[^"]*"' "$work/$name.$width.dom" | head -1 | tr -dc '0-9.')
    if [[ "$clashes" != 'data-label-clashes="0"' ]]; then
      echo "FAIL: $name.html at $width px: labels run into each other: ${clashes:-not measured}" >&2
      exit 1
    fi
    if [[ -z "$smallest" ]] || awk -v s="$smallest" 'BEGIN { exit !(s < 8) }'; then
      echo "FAIL: $name.html at $width px: the smallest label is ${smallest:-not measured} px high (8 at least)" >&2
      exit 1
    fi
  done
  chromium_run "$page" --window-size=1000,2400 --screenshot="$out/$name.png" >/dev/null 2>&1
  chromium_run "$page" --no-pdf-header-footer --print-to-pdf="$work/$name.pdf" >/dev/null 2>&1
  test -s "$out/$name.png"
  head -c 5 "$work/$name.pdf" | grep -q "%PDF-"  # it printed
  echo "$name.html: $drawn of $total charts drew, no labels clash at 1000 or 700 px (smallest $smallest px), no script error, printed; screenshot $out/$name.png"
done
