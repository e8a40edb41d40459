#!/usr/bin/env bash
# Times the whole `eocal calibrate` process on flights whose POS errors are
# correlated in time, beside the white solve of the same file in one run:
# make_bench_calibration --correlated (today's noise, the POS's six columns
# first-order Gauss-Markov, 300 s position and 100 s attitude, 10 Hz), then
# calibrate with noise_white.yaml (the sigmas alone: the white solve) and
# with noise.yaml (the correlation times: the chain of POS error states),
# alternately, so that both see the machine as it is.
#
#   bash tests/bench/correlated_process.sh [BUILD_DIR] [WORK_DIR]
#
# Three runs of each per size (10^4, 10^5, 10^6); the median wall time, the
# median user and system CPU seconds and the largest peak resident set size
# (GNU time's %M) of each, then the ratio of the medians.
set -euo pipefail
build=${1:-build}
work=${2:-$(mktemp -d)}
eocal="$build/apps/eocal"
make_flight="$build/tests/bench/make_bench_calibration"

printf '%-9s %-11s %-7s %-8s %-8s %-8s %s\n' sightings noise run wall_s user_s sys_s peak_rss_MiB
for n in 10000 100000 1000000; do
  mkdir -p "$work/f$n"
  "$make_flight" "$n" "$work/f$n" --correlated
  : >"$work/white" && : >"$work/correlated"
  for run in 1 2 3; do
    for noise in white correlated; do
      file=noise.yaml
      [[ $noise == white ]] && file=noise_white.yaml
      rm -f "$work/f$n/calibration.yaml"
      /usr/bin/time -f '%e %U %S %M' -o "$work/time" \
        "$eocal" calibrate --measurements "$work/f$n/measurements.csv" \
        --control-points "$work/f$n/control_points.csv" --noise "$work/f$n/$file" \
        -o "$work/f$n/calibration.yaml" >/dev/null 2>&1 || [[ $? -eq 1 ]]
      read -r wall user sys kib <"$work/time"
      echo "$wall $user $sys $kib" >>"$work/$noise"
      awk -v n="$n" -v q="$noise" -v r="$run" -v w="$wall" -v u="$user" -v s="$sys" -v k="$kib" \
        'BEGIN { printf "%-9d %-11s %-7d %-8.2f %-8.2f %-8.2f %.0f\n", n, q, r, w, u, s, k / 1024 }'
    done
  done
  for noise in white correlated; do
    sort -n "$work/$noise" | awk -v n="$n" -v q="$noise" '
      { w[NR] = $1; u[NR] = $2; s[NR] = $3; if ($4 > k) k = $4 }
      END { m = int((NR + 1) / 2); printf "%-9d %-11s %-7s %-8.2f %-8.2f %-8.2f %.0f\n", n, q, "median", w[m], u[m], s[m], k / 1024 }'
  done
  paste <(sort -n "$work/white") <(sort -n "$work/correlated") | awk -v n="$n" '
    { w[NR] = $1; c[NR] = $5 } END { m = int((NR + 1) / 2); printf "%-9d %-11s %-7s %.2f\n", n, "ratio", "median", c[m] / w[m] }'
  rm -rf "$work/f$n" "$work/white" "$work/correlated" "$work/time"
done
