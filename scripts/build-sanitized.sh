#!/usr/bin/env bash
# Configures and builds the AddressSanitizer + UndefinedBehaviorSanitizer build (clang++-14,
# with libFuzzer's coverage instrumentation) in build-fuzz/, or the folder given as
# $VOLVIS_FUZZ_BUILD: the given targets, or all of them (the test suite, the apps and the
# fuzz targets). The test suite and fuzz/run.sh share it, so CI builds it once.
# Usage: scripts/build-sanitized.sh [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${VOLVIS_FUZZ_BUILD:-build-fuzz}

# Line tables only: clang 14 crashes (in SelectionDAG::salvageDebugInfo) emitting full debug
# information for the packet tri-cubic filter, and the sanitizers' stack traces need only
# the lines. -O1: at -O2 clang unrolls the min/max grid's cell-code loops in full under
# the instrumentation and spends 11.7 minutes on renderer.cpp (1.9 at -O1).
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" \
  -DCMAKE_CXX_COMPILER=clang++-14 -DVOLVIS_SANITIZE=ON -DVOLVIS_FUZZ=ON >/dev/null
targets=()
for target in "$@"; do targets+=(--target "$target"); done
cmake --build "$build" -j "$(nproc)" "${targets[@]}"
