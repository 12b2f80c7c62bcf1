#!/usr/bin/env bash
# Peak resident memory and wall time of `volvis info` on one large int16 volume (random
# voxels, 1024x1024x512 = 1 GiB by default) in each format that stores voxels
# uncompressed, and a NIfTI file with a scaling (read twice), for volvis and optionally a
# BASELINE volvis, in turns. Files are written to a scratch folder under $TMPDIR (/tmp),
# one format at a time, and removed. Prints one line per format and executable: the
# median seconds and peak RSS over ROUNDS runs (3), and the peak as a multiple of the
# voxel bytes. FORMATS, a regular expression, picks formats by the names printed.
# Usage: bench/loading_memory.sh [VOLVIS [BASELINE]]
set -euo pipefail
volvis=$(realpath "${1:-build/volvis}")
baseline=${2:+$(realpath "$2")}
rounds=${ROUNDS:-3}
nx=${NX:-1024} ny=${NY:-1024} nz=${NZ:-512}
bytes=$((nx * ny * nz * 2))
scratch=$(mktemp -d "${TMPDIR:-/tmp}/volvis-loading.XXXXXX")
trap 'rm -rf "$scratch"' EXIT
cd "$scratch"
head -c "$bytes" /dev/urandom >voxels.raw

median() { sort -g | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }

# measure NAME ARGS...: `volvis info ARGS` with each executable in turns that swap every
# round (A B B A ...), ROUNDS times each.
measure() {
  local name=$1
  shift
  [[ $name =~ ${FORMATS:-.} ]] || return 0
  local exes=("$volvis")
  [[ -n $baseline ]] && exes=("$baseline" "$volvis")
  rm -f usage.*
  for round in $(seq "$rounds"); do
    local order=("${!exes[@]}")
    ((round % 2 == 0)) && order=($(printf '%s\n' "${order[@]}" | sort -rn))
    for i in "${order[@]}"; do
      /usr/bin/time -f '%e %M' -o usage "${exes[$i]}" info "$@" >/dev/null
      cat usage >>"usage.$i"
    done
  done
  for i in "${!exes[@]}"; do
    local t m
    t=$(cut -d' ' -f1 "usage.$i" | median)
    m=$(cut -d' ' -f2 "usage.$i" | median)
    awk -v n="$name" -v e="${exes[$i]}" -v t="$t" -v m="$m" -v b="$bytes" 'BEGIN {
      printf "%-14s %-24s %6.2f s  %7.0f MiB  %.2fx\n", n, e, t, m / 1024, m * 1024 / b }'
  done
}

raw=(--raw-dims "${nx}x${ny}x${nz}" --raw-type int16)
measure raw voxels.raw "${raw[@]}"
measure raw-big-end voxels.raw "${raw[@]}" --byte-order big

printf 'ObjectFileName: voxels.raw\nResolution: %d %d %d\nSliceThickness: 1 1 1\nFormat: SHORT\n' \
  "$nx" "$ny" "$nz" >voreen.dat
measure voreen-dat voreen.dat

printf 'NRRD0004\ntype: short\ndimension: 3\nsizes: %d %d %d\nendian: little\nencoding: raw\ndata file: voxels.raw\n' \
  "$nx" "$ny" "$nz" >detached.nhdr
measure nrrd-detached detached.nhdr

printf 'ObjectType = Image\nNDims = 3\nDimSize = %d %d %d\nElementType = MET_SHORT\nElementDataFile = voxels.raw\n' \
  "$nx" "$ny" "$nz" >detached.mhd
measure mhd-detached detached.mhd

# The formats with the voxels in the same file as the header: one at a time.
attached() {
  local name=$1 file=$2
  shift 2
  [[ $name =~ ${FORMATS:-.} ]] || return 0
  if [[ $file == *.gz ]]; then
    cat header voxels.raw | gzip -1 >"$file"
  else
    cat header voxels.raw >"$file"
  fi
  measure "$name" "$file" "$@"
  rm -f "$file"
}
printf 'NRRD0004\ntype: short\ndimension: 3\nsizes: %d %d %d\nendian: big\nencoding: raw\n\n' \
  "$nx" "$ny" "$nz" >header
attached nrrd-big-end attached.nrrd
printf 'ObjectType = Image\nNDims = 3\nDimSize = %d %d %d\nElementType = MET_SHORT\nElementDataFile = LOCAL\n' \
  "$nx" "$ny" "$nz" >header
attached mha attached.mha
printf '# AVS field file\nndim=3\ndim1=%d\ndim2=%d\ndim3=%d\nnspace=3\nveclen=1\ndata=short\nfield=uniform\n\f\f' \
  "$nx" "$ny" "$nz" >header
attached fld attached.fld
python3 - "$nx" "$ny" "$nz" <<'EOF' >/dev/null
import struct, sys
nx, ny, nz = map(int, sys.argv[1:])
def nifti_header(slope):
    h = bytearray(352)  # the 348-byte NIfTI-1 header and 4 bytes of no extensions
    struct.pack_into("<i", h, 0, 348)
    struct.pack_into("<8h", h, 40, 3, nx, ny, nz, 1, 1, 1, 1)
    struct.pack_into("<hh", h, 70, 4, 16)  # DT_INT16, 16 bits
    struct.pack_into("<8f", h, 76, 1, 1, 1, 1, 1, 1, 1, 1)
    struct.pack_into("<fff", h, 108, 352.0, slope, 0.0)  # vox_offset, scl_slope, scl_inter
    h[344:348] = b"n+1\0"
    return h
open("header", "wb").write(nifti_header(0.0))
open("header-scaled", "wb").write(nifti_header(0.5))
EOF
attached nifti attached.nii
attached nifti-gz attached.nii.gz
mv header-scaled header
attached nifti-scaled scaled.nii
# TU Wien .dat: X, Y and Z as uint16 little-endian.
printf "\\x$(printf %02x $((nx & 255)))\\x$(printf %02x $((nx >> 8)))" >header
printf "\\x$(printf %02x $((ny & 255)))\\x$(printf %02x $((ny >> 8)))" >>header
printf "\\x$(printf %02x $((nz & 255)))\\x$(printf %02x $((nz >> 8)))" >>header
attached tuwien-dat tuwien.dat

mkdir stack
split -b $((nx * ny * 2)) -d -a 4 --numeric-suffixes=1 voxels.raw stack/slice.
measure slice-stack stack/slice --slice-stack "${raw[@]}"
