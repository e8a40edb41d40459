#!/usr/bin/env bash
# Times the whole `eocal calibrate` process (read, both methods, covariance,
# model check, statistics, write) on synthetic flights of 10^3 to 10^6
# sightings from make_bench_calibration, and reports its peak memory.
#
#   bash tests/bench/calibrate_process.sh [BUILD_DIR] [WORK_DIR] [--every-term | --tie-targets | --tie-targets-in-time-order]
#
# Default: the five angles, default options, Table 1 noise. --every-term:
# today's noise, every term non-zero in the data and all 14 estimated.
# --tie-targets: today's noise, the five angles, a hundred sightings per
# tie target (10 to 10^4 of them) and three control points, --tie-targets,
# each target's rows together. --tie-targets-in-time-order: the same
# sightings as a flight logs them, the tracker moving from target to
# target (round robin): the speed must not depend on the order.
# BUILD_DIR defaults to build/, WORK_DIR to a fresh temporary folder (the
# 10^6-sighting input is ~250 MB). Five runs per size (three at 10^6); the
# minimum and the median wall time are printed last, beside the median user
# and system CPU seconds (two threads: user can exceed wall) and the largest
# peak resident set size (GNU time's %M).
set -euo pipefail
build=${1:-build}
work=${2:-$(mktemp -d)}
mode=${3:-}
eocal="$build/apps/eocal"
make_flight="$build/tests/bench/make_bench_calibration"
extra=()
if [[ "$mode" == "--tie-targets" || "$mode" == "--tie-targets-in-time-order" ]]; then
  extra=(--tie-targets --noise "$(dirname "$0")/../../examples/noise_modern.yaml")
elif [[ "$mode" == "--every-term" ]]; then
  extra=(--estimate pos_yaw,pos_pitch,pos_roll,gimbal_azimuth,gimbal_pitch,gimbal_pitch_index,gimbal_collimation,gimbal_axis_tilt,range_bias_m,range_scale_ppm,lever_arm_x_m,lever_arm_y_m,lever_arm_z_m,time_offset_s)
fi

printf '%-9s %-7s %-8s %-8s %-8s %s\n' sightings run wall_s user_s sys_s peak_rss_MiB
for n in 1000 10000 100000 1000000; do
  mkdir -p "$work/f$n"
  "$make_flight" "$n" "$work/f$n" $mode
  runs=5; [[ $n -ge 1000000 ]] && runs=3
  : >"$work/times"
  for run in $(seq "$runs"); do
    rm -f "$work/f$n/calibration.yaml"
    /usr/bin/time -f '%e %U %S %M' -o "$work/time" \
      "$eocal" calibrate --measurements "$work/f$n/measurements.csv" \
      --control-points "$work/f$n/control_points.csv" -o "$work/f$n/calibration.yaml" "${extra[@]}" \
      >/dev/null 2>&1 || [[ $? -eq 1 ]]  # exit 1 (a warning-level failure) still timed
    read -r wall user sys kib <"$work/time"
    echo "$wall $user $sys $kib" >>"$work/times"
    awk -v n="$n" -v r="$run" -v w="$wall" -v u="$user" -v s="$sys" -v k="$kib" \
      'BEGIN { printf "%-9d %-7d %-8.2f %-8.2f %-8.2f %.0f\n", n, r, w, u, s, k / 1024 }'
  done
  sort -n "$work/times" | awk -v n="$n" '
    { w[NR] = $1; u[NR] = $2; s[NR] = $3; if ($4 > k) k = $4 }
    END { m = int((NR + 1) / 2); printf "%-9d %-7s %-8.2f %-8.2f %-8.2f %.0f   (min %.2f s)\n", n, "median", w[m], u[m], s[m], k / 1024, w[1] }'
  rm -rf "$work/f$n" "$work/times" "$work/time"
done
