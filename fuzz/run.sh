#!/usr/bin/env bash
# Builds the libFuzzer targets (clang++-14, ASan + UBSan: scripts/build-sanitized.sh) in
# build-fuzz/ and runs each for SECONDS (default 30), starting from its seeds in
# fuzz/corpus/<target>/. New inputs go to build-fuzz/corpus/<target>/, findings to
# build-fuzz/findings/. Prints the executions per target and fails if any target found a
# crash, hang, leak or sanitizer report.
# Usage: fuzz/run.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
shift || true
build=${VOLVIS_FUZZ_BUILD:-build-fuzz}

VOLVIS_FUZZ_BUILD=$build scripts/build-sanitized.sh volvis_fuzzers

if [ $# -eq 0 ]; then
  set -- $(cd fuzz/corpus && ls)
fi
mkdir -p "$build/findings"

# fuzz_one TARGET: runs one target, then prints its line of the summary.
fuzz_one() {
  local target=$1 status=ok runs
  local log="$build/findings/$target.log"
  mkdir -p "$build/corpus/$target"
  # -timeout: one input taking over 10 s is a hang; -rss_limit_mb: the readers refuse
  # volumes over 64 MiB, so 1 GiB of memory in use means a reader ignores its limit.
  "$build/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=1024 \
    -print_final_stats=1 -artifact_prefix="$build/findings/$target-" \
    "$build/corpus/$target" "fuzz/corpus/$target" >"$log" 2>&1 || status=FOUND
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  printf '%-20s %10s executions in %ss  %s\n' "$target" "${runs:-?}" "$seconds" "$status"
}

# As many targets at once as there are cores; each fuzzer is single-threaded.
summary="$build/findings/summary.txt"
: >"$summary"
for target in "$@"; do
  while [ "$(jobs -rp | wc -l)" -ge "$(nproc)" ]; do wait -n || true; done
  fuzz_one "$target" >>"$summary" &
done
wait
sort "$summary"
if grep -q 'FOUND$' "$summary"; then
  echo "findings: see $build/findings/<target>.log and the inputs beside them" >&2
  exit 1
fi
