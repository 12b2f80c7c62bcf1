#!/usr/bin/env bash
# Takes the screenshots of `volvis view` in docs/viewer/ (each panel, each render mode) on
# the CT head, under a virtual X server. Each scene comes from `volvis render --dump-scene`
# with the same flags as the gallery less the image size, so the viewer opens what the
# command line renders, at the size of its view.
set -euo pipefail
cd "$(dirname "$0")/.."
volvis=${VOLVIS:-build/volvis}
datasets=${VOLVIS_DATASETS:-../shared/datasets}
out=docs/viewer
cthead="$datasets/CThead --slice-stack --raw-dims 256x256 --raw-type int16 --byte-order big --spacing 1,1,2"
headview="--azimuth 330 --elevation -15 --roll 180"  # CThead slice 1 is the top of the head
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
mkdir -p "$out"

# shot NAME PANEL RENDER-FLAGS...: the viewer on the scene those flags make; $view_flags
# are given to `volvis view` and $replay (input script lines) is played before the shot;
# $volume and $camera replace the CT head and its camera flags.
shot() {
  local name=$1 panel=$2
  local volume=${volume:-$cthead} camera=${camera-$headview}
  shift 2
  # shellcheck disable=SC2086  # the volume spec is meant to split into arguments
  "$volvis" render $volume $camera "$@" --dump-scene "$scratch/$name.json" \
    -o "$scratch/$name.png"
  # Without an image size of its own the scene renders at the view's size, as a volume
  # opened in the viewer does.
  python3 -c 'import json, sys
scene = json.load(open(sys.argv[1]))
del scene["image"]["width"], scene["image"]["height"]
json.dump(scene, open(sys.argv[1], "w"))' "$scratch/$name.json"
  printf '%b' "${replay:-wait 1\n}" >"$scratch/$name.txt"
  # shellcheck disable=SC2086
  xvfb-run -a -s "-screen 0 1600x1000x24" "$volvis" view $volume --scene "$scratch/$name.json" \
    --panel "$panel" --frames 3 ${view_flags:-} --replay "$scratch/$name.txt" \
    --screenshot "$out/$name.png"
  echo "$out/$name.png"
}

shot load load --tf ct-bone
shot raycaster-composite raycaster --tf ct-bone
replay='wait 2\nmove tf 0.62 0.5\nwait 2\n' \
  shot tf-skin tf --tf ct-skin --boundary --silhouette
replay='wait 2\nmove tf2d 0.45 0.3\nwait 2\n' \
  shot tf2d tf2d --scene docs/gallery/scenes/cthead-tf2d.json
# The crop box (its handles on the view) and a plane through the head.
shot clip clip --tf ct-bone --crop 0,255,40,255,0,224 --clip-plane 1,0,0,160
view_flags=--four-up shot four-up raycaster --tf ct-bone
shot mode-slicer raycaster --mode slicer
shot mode-mip raycaster --mode mip
shot mode-iso raycaster --mode iso --iso 1100
shot mode-gooch raycaster --tf ct-bone --shading gooch

# The walnut as the viewer opens it without a scene: the data-driven transfer functions
# and the opening view.
xvfb-run -a -s "-screen 0 1600x1000x24" "$volvis" view "$datasets/voreen/walnut.dat" \
  --frames 3 --screenshot "$out/walnut-opening.png"
echo "$out/walnut-opening.png"
# The CT head with patient orientation, which its files do not give: RPI (i towards the
# right, j posterior, k inferior, as a right-handed frame with slice 1 at the top of the
# head and the face at y = 0 has), in a detached NRRD header over the converted slices:
# the orbit turns about the patient's axes and the axes are lettered.
# shellcheck disable=SC2086
"$volvis" convert $cthead "$scratch/head.nhdr"
sed -e 's/^spacings: .*/space: left-posterior-superior\nspace directions: (-1,0,0) (0,1,0) (0,0,-2)\nspace origin: (0,0,0)/' \
  "$scratch/head.nhdr" >"$scratch/oriented-head.nhdr"
# Turned about the superior axis and raised, so that no axis points at the viewer.
volume="$scratch/oriented-head.nhdr" camera="--azimuth 35 --elevation 20" \
  shot oriented-head raycaster --tf ct-bone
