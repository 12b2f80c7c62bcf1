#!/usr/bin/env bash
# Measures the viewer while the user turns the volume: opens the CT head (or the volume
# given with --volume) under xvfb-run in a window of $VIEWER_WINDOW (default 1280x800;
# the image follows the view, 850x800 pixels) on the scene that the given `volvis render`
# flags make (default: compositing with the ct-bone transfer function, sample by sample,
# as the figures in docs/viewer.md were measured), replays a left drag across the view,
# and prints the time from the window opening to the first image (and to the full
# resolution of a large store, and from there to its first full-quality image), the
# images shown per second during the drag, the time from the release to full quality and
# the median render time of the drag's images and how often the drag's resolution level
# changed, from the viewer's --log-frames lines.
# Usage: scripts/viewer-frame-rate.sh [--volume FILE [--scene-volume FILE]] [RENDER FLAGS...]
# --scene-volume names the volume `volvis render` makes the scene on (default FILE; for a
# large OME-Zarr store, one of its levels, STORE/K, so that it is not read whole).
# $VIEWER_FLAGS adds flags to `volvis view` (e.g. --max-memory 2G).
set -euo pipefail
cd "$(dirname "$0")/.."
volvis=${VOLVIS_BUILD:-build}/volvis
datasets=${VOLVIS_DATASETS:-../shared/datasets}
volume=("$datasets/CThead" --slice-stack --raw-dims 256x256 --raw-type int16 --byte-order big
  --spacing 1,1,2)
view_flags=(--roll 180)  # the CT head upright
scene_volume=()
if [ "${1:-}" = --volume ]; then
  volume=("$2") view_flags=()
  shift 2
  if [ "${1:-}" = --scene-volume ]; then
    scene_volume=("$2")
    shift 2
  fi
fi
[ ${#scene_volume[@]} -gt 0 ] || scene_volume=("${volume[@]}")
[ $# -gt 0 ] || set -- --tf ct-bone --no-preintegration

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# 240 moves, one a frame: the drag lasts as long as 240 frames of the window take.
{
  echo "move view 0.3 0.5"
  echo "press left"
  for i in $(seq 1 240); do
    awk -v i="$i" 'BEGIN { printf "move view %.4f %.4f\n", 0.3 + 0.4 * i / 240, 0.5 + 0.1 * sin(i / 20) }'
  done
  echo "release left"
  echo "wait 600"
} >"$work/drag.txt"

"$volvis" render "${scene_volume[@]}" ${view_flags[@]+"${view_flags[@]}"} --size 64 "$@" \
  --dump-scene "$work/scene.json" \
  -o "$work/scene.png"
# Without an image size of its own the scene renders at the view's size.
python3 -c 'import json, sys
scene = json.load(open(sys.argv[1]))
del scene["image"]["width"], scene["image"]["height"]
json.dump(scene, open(sys.argv[1], "w"))' "$work/scene.json"
# Line-buffered, so that a viewer that is stopped leaves its lines.
xvfb-run -a -s "-screen 0 1600x1000x24" stdbuf -oL "$volvis" view "${volume[@]}" \
  --scene "$work/scene.json" --window-size "${VIEWER_WINDOW:-1280x800}" \
  --replay "$work/drag.txt" --frames 1 --log-frames ${VIEWER_FLAGS:-} >"$work/log.txt" ||
  echo "the viewer failed (exit status $?): what it logged follows" >&2

# "input T ms: event KIND NAME" (KIND 1 press, 2 release),
# "shown T ms: level L, WxH, rendered in R ms[, full quality]" and
# "volume T ms: DIMS[, a preview level]" (T from the window opening).
awk -v renders="$work/renders.txt" '
  /^volume / && !/preview/ && previewed && !refined { refined = 1; full_res = $2; dims = $4 }
  /^shown / && refined && !refined_shown && /full quality/ { refined_shown = $2 }
  /^volume / && /preview/ { previewed = 1 }
  /^shown / && !first { first = $2 }
  /^input / {
    if (!pressed && $5 == 1) { pressed = 1; press = $2 }
    else if (pressed && !released && $5 == 2) { released = 1; release = $2 }
  }
  /^shown / {
    if (pressed && !released) {
      n++; print $9 > renders
      if (n > 1 && $5 != level) changes++
      level = $5
    }
    if (released && !full && /full quality/) { full = 1; done = $2 }
  }
  END {
    if (first) printf "first image %.0f ms after the window opened\n", first
    if (refined) printf "full resolution (%s) loaded %.0f ms after the window opened\n",
                        dims, full_res
    if (refined_shown)
      printf "its first full-quality image %.0f ms after it loaded\n", refined_shown - full_res
    if (!released || n == 0) { print "no drag seen in the log" > "/dev/stderr"; exit 1 }
    printf "drag: %d images in %.0f ms = %.1f images/s\n", n, release - press,
           1000 * n / (release - press)
    printf "drag level changes: %d\n", changes
    if (full) printf "full quality %.0f ms after the release\n", done - release
    else print "full quality not reached"
  }' "$work/log.txt"
sort -n "$work/renders.txt" | awk '{ v[NR] = $1 } END {
  printf "median render of a drag image: %.1f ms\n", v[int((NR + 1) / 2)] }'
