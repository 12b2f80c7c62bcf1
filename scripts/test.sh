#!/usr/bin/env bash
# Builds VolVis and runs the whole test suite under ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
build=${VOLVIS_BUILD:-build}
ctest --test-dir "$build" --output-on-failure -j "$(nproc)"
