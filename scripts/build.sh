#!/usr/bin/env bash
# Configures and builds VolVis (Release), MPI rendering and the Python module included, in
# build/, or in the folder given as $VOLVIS_BUILD.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${VOLVIS_BUILD:-build}
# Distributed rendering over MPI is built by default here (VOLVIS_CMAKE_ARGS can turn it
# off: -DVOLVIS_MPI=OFF).
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DVOLVIS_MPI=ON -DVOLVIS_PYTHON=ON \
    ${VOLVIS_CMAKE_ARGS:-} >/dev/null
cmake --build "$build" -j "$(nproc)"
