#!/usr/bin/env bash
# The fuzz targets of fuzz/ under libFuzzer (clang 14, ASan + UBSan), built in
# their own folder (FUZZ_BUILD_DIR, default build-fuzz-clang) with only the
# libraries they need.
#   bash scripts/fuzz.sh TARGET [SECONDS]  fuzz one target (default 60 s); new
#                                          inputs gather in DIR/fuzz/work/TARGET,
#                                          crashes in DIR/fuzz/crashes/
#   bash scripts/fuzz.sh --ci [RUNS]       every target for RUNS executions
#                                          (default 20000), seeded, from a fresh
#                                          work folder: what scripts/test.sh runs
#   bash scripts/fuzz.sh --list            the targets
# A crash leaves its input in DIR/fuzz/crashes/; once fixed, copy it into
# fuzz/corpus/TARGET/ so that the CTest replay keeps it fixed.
set -euo pipefail
cd "$(dirname "$0")/.."
TARGETS=(wire_coordinator wire_worker checkpoint config tfrecord a3c)
if [ "${1:-}" = "--list" ]; then printf '%s\n' "${TARGETS[@]}"; exit 0; fi
if [ $# -lt 1 ]; then
  echo "usage: scripts/fuzz.sh TARGET [SECONDS] | --ci [RUNS] | --list" >&2
  exit 2
fi
DIR=${FUZZ_BUILD_DIR:-build-fuzz-clang}
CXX_CLANG=${CXX_CLANG:-clang++-14}

source scripts/offline-sources.sh
cmake -S . -B "$DIR" -G Ninja "${STRIDER_OFFLINE_CMAKE_ARGS[@]}" -DSTRIDER_FUZZ=ON -DCMAKE_CXX_COMPILER="$CXX_CLANG" \
  -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1" >/dev/null
cmake --build "$DIR" --target fuzz_all -- -j"$(nproc)" >"$DIR/fuzz-build.log" 2>&1 ||
  { tail -50 "$DIR/fuzz-build.log"; exit 1; }
seeds=$DIR/fuzz/seeds
rm -rf "$seeds"
"$DIR/fuzz/fuzz_seeds" "$seeds" >/dev/null
mkdir -p "$DIR/fuzz/crashes"

# run TARGET WORK_DIR LIBFUZZER_FLAGS...: fuzzes from the seeds and the
# checked-in corpus; prints one summary line.
run() {
  local t=$1 work=$2
  shift 2
  mkdir -p "$work"
  local log=$DIR/fuzz/$t.log corpus=() start=$EPOCHREALTIME
  [ -d "fuzz/corpus/$t" ] && corpus=("fuzz/corpus/$t")
  if ! "$DIR/fuzz/fuzz_$t" -artifact_prefix="$DIR/fuzz/crashes/$t-" -timeout=10 \
      -print_final_stats=1 "$@" "$work" "$seeds/$t" "${corpus[@]}" >"$log" 2>&1; then
    tail -40 "$log"
    echo "fuzz_$t: FAILED (input in $DIR/fuzz/crashes/, log $log)"
    return 1
  fi
  local runs
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  awk -v t="$t" -v r="$runs" -v s="$start" -v e="$EPOCHREALTIME" -v n="$(ls "$work" | wc -l)" \
    'BEGIN { printf "fuzz_%s: %d executions in %.1f s, %.0f exec/s, %d new corpus input(s)\n",
             t, r, e - s, r / (e - s), n }'
}

if [ "$1" = "--ci" ]; then
  runs=${2:-20000}
  failed=0
  for t in "${TARGETS[@]}"; do
    rm -rf "$DIR/fuzz/work/$t"
    run "$t" "$DIR/fuzz/work/$t" -runs="$runs" -seed=1 -max_total_time=120 || failed=1
  done
  exit $failed
fi
t=$1
[[ " ${TARGETS[*]} " == *" $t "* ]] || { echo "unknown target $t (--list)" >&2; exit 2; }
run "$t" "$DIR/fuzz/work/$t" -max_total_time="${2:-60}"
