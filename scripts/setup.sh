#!/usr/bin/env bash
# Sets everything up on a fresh Debian bookworm machine and runs the main job: installs the
# packages, builds, and renders a built-in volume (or the volume given as the first argument).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
volume=${1:-builtin:marschner-lobb}
build/volvis info "$volume"
