#!/usr/bin/env bash
# Builds eocal and runs every test (unit and end-to-end) with ctest.
#   bash scripts/test.sh
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/build.sh"
cd "$root/build"
ctest --output-on-failure -j2 --timeout 600
