#!/usr/bin/env bash
# One bounded fuzz run: replay the committed corpus and regression inputs,
# then fuzz for SECONDS from a copy of the corpus (the committed one is never
# written). Fails on any crash, leak or sanitizer report; prints the
# executions done.
#   run_fuzz.sh TARGET CORPUS REGRESSIONS WORK SECONDS
set -euo pipefail
target=$1 corpus=$2 regressions=$3 work=$4 seconds=$5
rm -rf "$work" && mkdir -p "$work/corpus" "$work/artifacts"
cp -r "$corpus"/. "$work/corpus/"
if [[ -d "$regressions" ]] && compgen -G "$regressions/*" >/dev/null; then
  "$target" -runs=0 "$regressions"/* 2>&1 | tail -1
fi
"$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
  -artifact_prefix="$work/artifacts/" -print_final_stats=1 "$work/corpus" 2>"$work/log" || {
  tail -40 "$work/log" >&2
  exit 1
}
grep -E '^stat::number_of_executed_units|^Done' "$work/log" || tail -3 "$work/log"
