#!/usr/bin/env bash
# Runs every eocal command on the bundled examples and records what each
# wrote: its output files, its standard output and error, and its exit
# status. The golden test (tests/golden/CMakeLists.txt) compares the
# SHA-256 of every one of them with tests/golden/expected.sha256, so that
# a change of any output byte of any example is seen.
#   bash tests/golden/run_examples.sh EOCAL SOURCE_DIR WORK_DIR
#   bash tests/golden/run_examples.sh EOCAL SOURCE_DIR WORK_DIR --update   # rewrite expected.sha256
# Paths are relative to WORK_DIR, so that the files (which record their
# inputs' paths) are the same wherever the repository is cloned.
set -uo pipefail
eocal="$1"; src="$2"; work="$3"; update="${4:-}"
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 2
cp -r "$src/examples" ex
mkdir -p run out
export EOCAL_PROGRESS_DELAY_S=1000  # no progress line

# step NAME ARGS...: runs eocal with ARGS, its standard output, error and
# status kept as run/NAME.{out,err,status}.
step() {
  local name="$1"; shift
  "$eocal" "$@" >"run/$name.out" 2>"run/$name.err"
  echo $? >"run/$name.status"
}

paper=(--measurements paper/measurements.csv --control-points paper/control_points.csv)
modern=(--measurements modern/measurements.csv --control-points modern/control_points.csv
        --noise ex/noise_modern.yaml --holdout-routes V1,V2)
ties=(--measurements ties/measurements.csv --control-points ties/control_points.csv
      --noise ex/noise_modern.yaml --holdout-routes V1 --tie-targets)

step simulate_paper simulate ex/paper_flight.yaml -o paper
step simulate_modern simulate ex/modern_flight.yaml -o modern
step simulate_raw simulate ex/modern_flight.yaml -o raw --raw --trajectory-format sbet
step simulate_raw_csv simulate ex/paper_simulation.yaml -o rawcsv --raw --trajectory-rate-hz 20
step simulate_ties simulate ex/tie_targets.yaml -o ties

step calibrate_paper calibrate "${paper[@]}" --holdout-routes L4,L5 -o out/paper.yaml --geojson out/paper_map.geojson
step calibrate_paper_linear calibrate "${paper[@]}" --method linear --loss none -o out/paper_linear.yaml
step calibrate_paper_cauchy calibrate "${paper[@]}" --method nonlinear --loss cauchy --noise ex/noise_table1.yaml -o out/paper_cauchy.yaml
step calibrate_example calibrate --measurements ex/flight/measurements.csv --control-points ex/flight/control_points.csv -o out/example.yaml
step calibrate_modern_five calibrate "${modern[@]}" --write-failed -o out/modern_five.yaml
step calibrate_modern_auto calibrate "${modern[@]}" --estimate auto -o out/modern_auto.yaml
step calibrate_modern_terms calibrate "${modern[@]}" --estimate pos_yaw,pos_pitch,pos_roll,gimbal_azimuth,gimbal_pitch,range_bias_m,lever_arm_x_m,lever_arm_z_m,time_offset_s --prior out/modern_five.yaml --accept-status model-failure -o out/modern_terms.yaml
step calibrate_modern_model calibrate "${modern[@]}" --model out/modern_auto.yaml -o out/modern_model.yaml
step calibrate_ties calibrate "${ties[@]}" --targets-out out/tie_targets.csv -o out/ties.yaml --geojson out/ties_map.geojson
step sightings_raw sightings --trajectory raw/trajectory.sbet --events raw/events.csv -o out/joined.csv
step sightings_raw_csv sightings --trajectory rawcsv/trajectory.csv --events rawcsv/events.csv -o out/joined_csv.csv --sort
step calibrate_raw calibrate --measurements out/joined.csv --control-points raw/control_points.csv --noise raw/raw_noise.yaml --holdout-routes V1,V2 --estimate auto -o out/raw.yaml

step validate_paper validate "${paper[@]}" --calibration out/paper.yaml --json out/validate_paper.json
step validate_modern validate --measurements modern/measurements.csv --control-points modern/control_points.csv --calibration out/modern_auto.yaml --json out/validate_modern.json
step geolocate_paper geolocate "${paper[@]}" --calibration out/paper.yaml -o out/targets_paper.csv --geojson out/targets_paper.geojson
step geolocate_modern_uncertainty geolocate --measurements modern/measurements.csv --calibration out/modern_auto.yaml --uncertainty --noise ex/noise_modern.yaml -o out/targets_modern.csv
step geolocate_example_format1 geolocate --measurements ex/flight/measurements.csv --calibration ex/flight/calibration_truth.yaml -o out/targets_example.csv
step locate_ties locate --measurements ties/measurements.csv --calibration out/ties.yaml --noise ex/noise_modern.yaml --control-points ties/control_points.csv -o out/located_ties.csv --geojson out/located_ties.geojson
step locate_modern locate --measurements modern/measurements.csv --calibration out/modern_auto.yaml --noise ex/noise_modern.yaml --control-points modern/control_points.csv -o out/located_modern.csv
step compare_modern compare out/modern_five.yaml out/modern_auto.yaml --accept-status model-failure --json out/compare_modern.json
step compare_paper compare out/paper.yaml out/paper_cauchy.yaml --json out/compare_paper.json
step plan_paper plan ex/paper_flight.yaml --json out/plan_paper.json
step plan_modern plan ex/modern_flight.yaml --estimate pos_yaw,pos_pitch,pos_roll,gimbal_azimuth,gimbal_pitch,range_bias_m,lever_arm_x_m,lever_arm_z_m,time_offset_s --json out/plan_modern.json
step montecarlo_paper montecarlo ex/paper_flight.yaml --trials 40 --json out/montecarlo_paper.json --report out/montecarlo_paper.html
step montecarlo_ties montecarlo ex/tie_targets.yaml --trials 8 --json out/montecarlo_ties.json
step report_paper report "${paper[@]}" --holdout-routes L4,L5 -o out/report_paper.html
step report_modern report "${modern[@]}" --estimate auto -o out/report_modern.html
step report_ties report "${ties[@]}" -o out/report_ties.html
step report_calibration report "${paper[@]}" --calibration out/paper.yaml -o out/report_calibration.html

# The manifest: every file written, with its SHA-256.
find paper modern raw rawcsv ties out run -type f | LC_ALL=C sort | xargs sha256sum >manifest.sha256
if [[ "$update" == --update ]]; then
  cp manifest.sha256 "$src/tests/golden/expected.sha256"
  echo "golden: wrote $src/tests/golden/expected.sha256 ($(wc -l <manifest.sha256) files)"
  exit 0
fi
if diff -u "$src/tests/golden/expected.sha256" manifest.sha256 >diff.txt; then
  echo "golden: all $(wc -l <manifest.sha256) outputs are byte for byte the expected ones"
else
  echo "golden: outputs differ from tests/golden/expected.sha256 (- expected, + now); the files are in $work:"
  grep '^[-+][0-9a-f]' diff.txt | head -60
  exit 1
fi
