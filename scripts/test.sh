#!/usr/bin/env bash
# Builds eocal and runs every test: the unit and end-to-end tests (Release),
# a bounded run of every reader's fuzz target (clang, AddressSanitizer +
# UndefinedBehaviorSanitizer) and the tests of geolocate's two threads under
# ThreadSanitizer (a small build of io alone). This is what CI runs (.ci/run).
#   bash scripts/test.sh             # the suite and the fuzz run
#   bash scripts/test.sh --sanitize  # also the whole suite again under
#                                    # AddressSanitizer + UBSan (a second full
#                                    # build: run it before a release)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
sanitize=false
for arg in "$@"; do
  case "$arg" in
    --sanitize) sanitize=true ;;
    *) echo "usage: bash scripts/test.sh [--sanitize]" >&2; exit 2 ;;
  esac
done
bash "$root/scripts/build.sh"
cd "$root"
echo "== the test suite (Release) =="
ctest --test-dir build --output-on-failure -j2 --timeout 600
echo "== fuzzing every reader =="
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz
ctest --preset fuzz
echo "== the threaded code (geolocate, background sync of outputs) under ThreadSanitizer =="
cmake --preset tsan >/dev/null
cmake --build --preset tsan
ctest --preset tsan
if $sanitize; then
  echo "== the test suite under AddressSanitizer + UndefinedBehaviorSanitizer =="
  cmake --preset asan >/dev/null
  cmake --build --preset asan
  ctest --preset asan
fi
