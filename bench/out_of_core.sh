#!/usr/bin/env bash
# Out-of-core frame times against the volume's size: for each size N (default 512 1024
# 2048 3072), writes the N^3 uint8 phantom of bench/write_phantom.cpp raw to a scratch
# folder under $TMPDIR (/tmp), runs `volvis bench --out-of-core` on it within BUDGET
# (default 4G): cold and warm frames of compositing and MIP, FRAMES directions (default
# 3), and the same frames in memory where the voxels are at most IN_MEMORY_UP_TO bytes
# (default 8 GiB); then removes the file. ZARR_SIZES (default 512) are benchmarked as an
# OME-Zarr store too (`volvis convert`, in memory). A run holding more than 6 GiB (voxels
# in memory plus the budget) takes the lock file BIGMEM_LOCK with flock(1) where that is
# set. Prints each run's table (see docs/performance.md) and writes OUT/N.json
# (OUT/N-zarr.json), OUT defaulting to ooc-out.
# Usage: [BUDGET=4G FRAMES=3 OUT=dir BIGMEM_LOCK=file] bench/out_of_core.sh [N ...]
set -euo pipefail
build=$(realpath "${VOLVIS_BUILD:-build}")
volvis=$build/volvis
phantom=$build/volvis_write_phantom
budget=${BUDGET:-4G}
frames=${FRAMES:-3}
in_memory_up_to=${IN_MEMORY_UP_TO:-$((8 << 30))}
zarr_sizes=" ${ZARR_SIZES-512} "
out=$(realpath -m "${OUT:-ooc-out}")
sizes=("$@")
((${#sizes[@]})) || sizes=(512 1024 2048 3072)
mkdir -p "$out"
scratch=$(mktemp -d "${TMPDIR:-/tmp}/volvis-ooc.XXXXXX")
trap 'rm -rf "$scratch"' EXIT

budget_bytes=$(numfmt --from=iec "$budget")
# bench VOXEL_BYTES JSON FILE ARGS...: `volvis bench --out-of-core FILE ARGS`, in memory
# too where the voxels allow, under the lock where the run needs more than 6 GiB.
bench() {
  local bytes=$1 json=$2 file=$3
  shift 3
  local run=("$volvis" bench --out-of-core "$file" "$@" --max-memory "$budget"
    --frames "$frames" --json "$json")
  local held=$budget_bytes
  if ((bytes <= in_memory_up_to)); then
    held=$((held + bytes))
  else
    run+=(--no-in-memory)
  fi
  if ((held > (6 << 30))) && [[ -n ${BIGMEM_LOCK:-} ]]; then
    run=(flock "$BIGMEM_LOCK" "${run[@]}")
  fi
  nice -n 19 "${run[@]}"
}

echo "$(date -u) $(uptime)"
for n in "${sizes[@]}"; do
  raw=$scratch/phantom-$n.raw
  bytes=$((n * n * n))
  start=$(date +%s)
  nice -n 19 "$phantom" "$n" "$raw"
  echo "phantom $n^3 written in $(($(date +%s) - start)) s"
  layout=(--raw-dims "${n}x${n}x${n}" --raw-type uint8)
  bench "$bytes" "$out/$n.json" "$raw" "${layout[@]}"
  if [[ $zarr_sizes == *" $n "* ]]; then
    nice -n 19 "$volvis" convert "$raw" "${layout[@]}" "$scratch/phantom-$n.ome.zarr"
    rm -f "$raw"
    bench "$bytes" "$out/$n-zarr.json" "$scratch/phantom-$n.ome.zarr"
    rm -rf "$scratch/phantom-$n.ome.zarr"
  fi
  rm -f "$raw"
done
echo "$(date -u) $(uptime)"
