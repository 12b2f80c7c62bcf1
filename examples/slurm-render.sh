#!/usr/bin/env bash
# A turntable of a large volume rendered across nodes with VolVis's distributed renderer
# (docs/distributed.md): one MPI rank per node, each rendering its brick of the volume
# with all of its node's cores, composited by binary swap; rank 0 writes each frame.
#
#   sbatch --nodes=8 examples/slurm-render.sh /scratch/$USER/head-2048.nhdr frames/
#   sbatch --nodes=8 examples/slurm-render.sh VOLUME OUTDIR [FRAMES [RENDER FLAGS...]]
#
# VOLUME should be a format whose voxels every rank can read by offsets (raw, NRRD with
# raw encoding, Voreen or TU Wien .dat, a slice stack) on a file system all nodes see:
# then each rank reads only its brick. Other formats are read whole by rank 0, which
# must then hold the whole volume. Each frame is one job step, which reads the bricks
# again: on a parallel file system that is a few seconds per frame for a volume of tens
# of GB; the rendering and compositing are the rest. Everything after FRAMES goes to
# `volvis render` as it is (--mode, --tf, --scene FILE.json, ...).
#
# The #SBATCH lines are defaults that the sbatch command line overrides; the partition,
# the modules and the MPI plugin differ from site to site.
#SBATCH --job-name=volvis-turntable
#SBATCH --nodes=8
#SBATCH --ntasks-per-node=1
#SBATCH --exclusive
#SBATCH --time=01:00:00
#SBATCH --output=volvis-turntable-%j.log
set -euo pipefail

volume=${1:?usage: sbatch examples/slurm-render.sh VOLUME OUTDIR [FRAMES [FLAGS...]]}
out=${2:?usage: sbatch examples/slurm-render.sh VOLUME OUTDIR [FRAMES [FLAGS...]]}
frames=${3:-72}
shift $(($# < 3 ? $# : 3))
volvis=${VOLVIS:-${SLURM_SUBMIT_DIR:-.}/build/volvis}
# The cores of each node: Slurm's count where the site sets one, else every core.
threads=${SLURM_CPUS_ON_NODE:-0}
# srun starts the ranks; its MPI plugin must match Open MPI's build (Debian's uses
# PMIx). Where srun cannot start MPI programs, `mpirun --map-by node` inside the
# allocation does the same.
launch=(srun --mpi="${VOLVIS_SRUN_MPI:-pmix}" --ntasks-per-node=1)
# module load openmpi    # where the site provides Open MPI as a module

mkdir -p "$out"
echo "volvis: $frames frames of $volume on $SLURM_JOB_NUM_NODES nodes, $threads threads each"
for ((i = 0; i < frames; i++)); do
  azimuth=$((360 * i / frames))
  frame=$(printf '%s/frame-%04d.png' "$out" "$i")
  "${launch[@]}" "$volvis" render "$volume" --azimuth "$azimuth" --elevation 20 \
    --size 1920x1080 --threads "$threads" --stats -o "$frame" "$@"
done
echo "volvis: wrote $out/frame-0000.png ... (ffmpeg -i $out/frame-%04d.png turntable.mp4)"
