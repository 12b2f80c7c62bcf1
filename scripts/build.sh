#!/usr/bin/env bash
# Configures and builds VolVis (Release), the Python module included, in build/, or in the
# folder given as $VOLVIS_BUILD.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${VOLVIS_BUILD:-build}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DVOLVIS_PYTHON=ON \
    ${VOLVIS_CMAKE_ARGS:-} >/dev/null
cmake --build "$build" -j "$(nproc)"
