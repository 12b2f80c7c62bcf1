#!/usr/bin/env bash
# Sets everything up on a fresh Debian bookworm machine and runs the main job: installs the
# packages, builds (the Python module included), puts the module on Debian python3's path,
# and renders a volume to volvis.png. With no arguments it renders the
# built-in Marschner–Lobb volume; otherwise the arguments are passed to `volvis render`
# (a volume, then any render options).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
scripts/install-python-path.sh
if [ $# -eq 0 ]; then
  set -- builtin:marschner-lobb --mode iso --iso 0.5 --azimuth 30 --elevation 25 --size 512
fi
build/volvis render "$@" -o volvis.png --stats
echo "wrote $(pwd)/volvis.png"
