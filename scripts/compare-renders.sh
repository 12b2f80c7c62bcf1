#!/usr/bin/env bash
# Renders a grid of scenes (every mode, filter and shading model, both projections,
# jitter on and off, 8-bit, 16-bit and float volumes) with two volvis binaries and
# reports every image that differs in a single byte. For changes that must keep every
# image as it was: scripts/compare-renders.sh OLD_VOLVIS NEW_VOLVIS [DATASETS].
set -euo pipefail
old=$1 new=$2 datasets=${3:-"$(dirname "$0")/../../shared/datasets"}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
volumes=(builtin:marschner-lobb builtin:shepp-logan:96)
[ -f "$datasets/voreen/nucleon.dat" ] && volumes+=("$datasets/voreen/nucleon.dat")
[ -f "$datasets/voreen/walnut.dat" ] && volumes+=("$datasets/voreen/walnut.dat")
views=("--azimuth 30 --elevation 20" "--azimuth 200 --elevation -65 --projection perspective"
       "--azimuth 90 --elevation 0 --jitter")
cases=0 differing=0
for volume in "${volumes[@]}"; do
  for mode in slicer mip composite iso tf2d; do
    for interp in nearest linear cubic; do
      for shading in none phong gooch; do
        case $mode in slicer|mip) [ "$shading" = none ] || continue ;; esac
        for v in "${!views[@]}"; do
          # A flag the mode does not read is refused: the slicer and MIP take no
          # --shading, the slicer (one sample on its plane) no --jitter.
          view=${views[$v]} shading_flag="--shading $shading"
          case $mode in slicer|mip) shading_flag="" ;; esac
          [ "$mode" = slicer ] && view=${view% --jitter}
          args="$volume --mode $mode --interp $interp $shading_flag $view --size 96"
          # shellcheck disable=SC2086
          "$old" render $args -o "$out/old.png" >/dev/null
          # shellcheck disable=SC2086
          "$new" render $args -o "$out/new.png" >/dev/null
          cases=$((cases + 1))
          if ! cmp -s "$out/old.png" "$out/new.png"; then
            differing=$((differing + 1))
            echo "differs: $args"
          fi
        done
      done
    done
  done
done
echo "$cases scenes, $differing differing"
[ "$differing" -eq 0 ]
