#!/usr/bin/env bash
# Sets up the machine, builds icedem and runs the whole test suite.
#   scripts/test.sh [PRESET]     PRESET: release (default), debug or asan
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
scripts/setup.sh --test
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$(nproc)"
ctest --preset "$preset"
