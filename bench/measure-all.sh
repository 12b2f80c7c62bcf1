#!/usr/bin/env bash
# Every measurement of docs/performance.md in one run, into OUT (default bench-out/):
# VTK against volvis on the grid of views, an older volvis against this one (if BASELINE,
# a volvis executable, is given) alternating case by case, 1 against 2 threads alternating
# frame by frame, the cost against image and volume size, and the kernel benchmarks. Each file holds the
# raw output; the tables in docs/performance.md are medians over its rounds.
# Usage: bench/measure-all.sh [BASELINE [OUT]]
set -euo pipefail
cd "$(dirname "$0")/.."
volvis=${VOLVIS_BUILD:-build}/volvis
benchmarks=${VOLVIS_BUILD:-build}/volvis_benchmarks
baseline=${1:-}
out=${2:-bench-out}
rounds=${ROUNDS:-3}
datasets=${VOLVIS_DATASETS:-../shared/datasets}
mkdir -p "$out"
{ date; uptime; } >"$out/machine.txt"

bench/vtk_compare --volvis "$volvis" --rounds "$rounds" --frames 3 --datasets "$datasets" \
  --out "$out/vtk" --json "$out/vtk.json" >"$out/vtk.txt"

suite='(ct-like-256|cthead)/(composite|composite-phong|mip|iso)/(linear|cubic)/512'
bench() { "$1" bench --frames 3 --datasets "$datasets" "${@:2}" | grep -v '^#'; }
# One process per case, baseline and volvis in turns that swap every round (ABBA), so
# that both share the machine's drift, which between two whole-suite runs one after the
# other is larger than the differences being measured.
for round in $(seq "$rounds"); do
  for case in $("$volvis" bench --list --filter "$suite"); do
    order="volvis"
    if [ -n "$baseline" ]; then
      order=$([ $((round % 2)) = 1 ] && echo "baseline volvis" || echo "volvis baseline")
    fi
    for who in $order; do
      echo "== $who"
      if [ "$who" = baseline ]; then exe=$baseline; else exe=$volvis; fi
      bench "$exe" --filter "^$case\$"
    done
  done
done >"$out/suite.txt"

# 1 and 2 threads frame by frame in one process, so that both see the same load.
for _ in $(seq "$rounds"); do
  bench "$volvis" --threads 1,2 --filter 'ct-like-256/(composite|composite-phong|mip|iso)/linear/512'
done >"$out/threads.txt"

for _ in $(seq "$rounds"); do
  bench "$volvis" --filter 'ct-like-256/(composite|composite-phong)/linear/(256|512|1024)|ct-like-(128|256|384|512)/(composite|mip)/linear/512'
done >"$out/scaling.txt"

"$benchmarks" --benchmark_min_time=0.2 >"$out/kernels.txt" 2>&1
{ date; uptime; } >>"$out/machine.txt"
echo "results in $out/"
