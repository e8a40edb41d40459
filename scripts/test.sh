#!/usr/bin/env bash
# Builds eocal and runs every test: the unit and end-to-end tests (Release),
# the same suite again under AddressSanitizer + UndefinedBehaviorSanitizer,
# and a bounded run of every reader's fuzz target.
#   bash scripts/test.sh
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/build.sh"
cd "$root"
echo "== the test suite (Release) =="
ctest --test-dir build --output-on-failure -j2 --timeout 600
echo "== the test suite under AddressSanitizer + UndefinedBehaviorSanitizer =="
cmake --preset asan >/dev/null
cmake --build --preset asan
ctest --preset asan
echo "== fuzzing every reader =="
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz
ctest --preset fuzz
