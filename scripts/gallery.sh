#!/usr/bin/env bash
# Renders the gallery (every mode, every filter, each shading option) of the CT head and
# the Marschner–Lobb volume into docs/gallery/, and writes docs/gallery.md showing each
# image with the command line that made it.
set -euo pipefail
cd "$(dirname "$0")/.."
volvis=${VOLVIS:-build/volvis}
datasets=${VOLVIS_DATASETS:-../shared/datasets}
out=docs/gallery
size=${GALLERY_SIZE:-384}
cthead="$datasets/CThead --slice-stack --raw-dims 256x256 --raw-type int16 --byte-order big --spacing 1,1,2"
ml="builtin:marschner-lobb"
mlview="--azimuth 30 --elevation 25"
headview="--azimuth 330 --elevation -15 --roll 180"  # CThead slice 1 is the top of the head

page=docs/gallery.md
{
  echo "# Gallery"
  echo
  echo "Every render mode, reconstruction filter and shading option, on the CT head"
  echo "(\`../shared/datasets/CThead\`, 256×256×113 int16, voxels 1:1:2) and the built-in"
  echo "Marschner–Lobb signal (41³). Made by \`scripts/gallery.sh\`; each image shows the"
  echo "command line that rendered it and the time \`--stats\` reported on this project's"
  echo "2-core build machine."
  echo
} >"$page"

# render NAME TITLE ARGS...: renders docs/gallery/NAME.png and adds it to the page.
render() {
  local name=$1 title=$2
  shift 2
  local stats
  stats=$("$volvis" render "$@" --size "$size" -o "$out/$name.png" --stats)
  local shown="volvis render ${*//$datasets/..\/shared\/datasets} -o $name.png"
  {
    echo "## $title"
    echo
    echo "![$title](gallery/$name.png)"
    echo
    echo '```sh'
    echo "$shown"
    echo '```'
    echo "$stats"
    echo
  } >>"$page"
  echo "$name: $stats"
}

# shellcheck disable=SC2086  # the volume specs above are meant to split into arguments
{
render head-slicer "CT head: slicer" $cthead $headview --mode slicer
render head-mip "CT head: MIP" $cthead $headview --mode mip
render head-skin "CT head: compositing, skin preset, Phong" $cthead $headview --tf ct-skin
render head-bone "CT head: compositing, bone preset, Phong, tri-linear" $cthead $headview --tf ct-bone
render head-bone-nearest "CT head: bone, nearest neighbour" $cthead $headview --tf ct-bone --interp nearest
render head-bone-cubic "CT head: bone, tri-cubic" $cthead $headview --tf ct-bone --interp cubic
render head-bone-unshaded "CT head: bone, unshaded" $cthead $headview --tf ct-bone --shading none
render head-bone-gooch "CT head: bone, Gooch tone shading" $cthead $headview --tf ct-bone --shading gooch
render head-skin-enhanced "CT head: skin with boundary and silhouette enhancement" $cthead $headview --tf ct-skin --boundary --silhouette
render head-iso "CT head: isosurface at 1100, Phong" $cthead $headview --mode iso --iso 1100
render head-bone-shadows "CT head: bone, Phong, volumetric shadows" $cthead $headview --tf ct-bone --shadows
render head-skin-ao "CT head: skin, Phong, ambient occlusion" $cthead $headview --tf ct-skin --ao 1 --ao-radius 8
render head-iso-shadows "CT head: isosurface at 1100, shadows from a point light" $cthead $headview --mode iso --iso 1100 --shadows --light-distance 3
render head-iso-gooch "CT head: isosurface at 800 (skin), Gooch" $cthead $headview --mode iso --iso 800 --shading gooch --iso-color 0.9,0.7,0.6
render head-tf2d "CT head: 2D transfer function (two triangle widgets)" $cthead $headview --scene docs/gallery/scenes/cthead-tf2d.json
render head-skin-clipped "CT head: skin, cut by the plane x = 128, flat cut face" $cthead $headview --tf ct-skin --clip-plane 1,0,0,128 --flat-cut-faces
render head-iso-cropped "CT head: isosurface at 1100, cropped to z <= 120" $cthead $headview --mode iso --iso 1100 --crop 0,255,0,255,0,120
render head-pathtrace "CT head: path tracing, bone preset, 64 samples per pixel" $cthead $headview --mode pathtrace --tf ct-bone --samples 64
render ml-slicer "Marschner–Lobb: slicer" $ml $mlview --mode slicer
render ml-mip "Marschner–Lobb: MIP" $ml $mlview --mode mip
render ml-composite "Marschner–Lobb: compositing, tri-linear" $ml $mlview --tf docs/gallery/scenes/ml-tf.json
render ml-composite-nearest "Marschner–Lobb: compositing, nearest neighbour" $ml $mlview --tf docs/gallery/scenes/ml-tf.json --interp nearest
render ml-composite-cubic "Marschner–Lobb: compositing, tri-cubic" $ml $mlview --tf docs/gallery/scenes/ml-tf.json --interp cubic
render ml-iso "Marschner–Lobb: isosurface at 0.5, tri-linear" $ml $mlview --mode iso --iso 0.5
render ml-iso-nearest "Marschner–Lobb: isosurface at 0.5, nearest neighbour" $ml $mlview --mode iso --iso 0.5 --interp nearest
render ml-iso-cubic "Marschner–Lobb: isosurface at 0.5, tri-cubic" $ml $mlview --mode iso --iso 0.5 --interp cubic
render ml-iso-gooch "Marschner–Lobb: isosurface, Gooch" $ml $mlview --mode iso --iso 0.5 --shading gooch
render ml-tf2d "Marschner–Lobb: 2D transfer function" $ml $mlview --scene docs/gallery/scenes/ml-tf2d.json
render ml-pathtrace "Marschner–Lobb: path tracing, forward scattering (g = 0.5), 64 samples per pixel" $ml $mlview --mode pathtrace --tf docs/gallery/scenes/ml-tf.json --anisotropy 0.5 --light-intensity 20 --environment 1.5 --samples 64
}
