#!/usr/bin/env bash
# `strider bench load` swept over simulated workers x population x network
# size, one row of figures a run in OUT/sweep.jsonl, plotted to OUT/sweep.png
# (gnuplot): the coordinator's busy and wall time per generation, its peak
# memory, and the bytes per generation, against the workers, one line per
# (population, parameters).
#
#   scripts/bench_load_sweep.sh [--workers "50 200 1000 2000 5000 10000"]
#       [--populations "1000 20000 100000"] [--hidden "40,40 128,128"]
#       [--generations 3] [--out docs/results/bench-load-sweep]
#       [--label "what machine, how loaded"] [--strider build/app/strider]
#
# 40,40 is 2,804 parameters, 128,128 is 20,228. A row's fields: workers,
# population, params, busy_ms and wall_ms (medians over the generations),
# peak_mb (the coordinator's VmHWM), bytes_per_gen (in + out, median),
# generations (completed), sim_processes, problems (what `bench load`
# reports as DROPPED; 0 when clean). A run that cannot start (a limit) is
# reported and skipped. The whole grid takes hours: pass smaller lists to try.
set -euo pipefail

workers="50 200 1000 2000 5000 10000"
populations="1000 20000 100000"
hidden="40,40 128,128"
generations=3
out=docs/results/bench-load-sweep
label=""
strider=build/app/strider
while [ $# -gt 0 ]; do
  case "$1" in
    --workers) workers=$2 ;;
    --populations) populations=$2 ;;
    --hidden) hidden=$2 ;;
    --generations) generations=$2 ;;
    --out) out=$2 ;;
    --label) label=$2 ;;
    --strider) strider=$2 ;;
    *)
      echo "bench_load_sweep: unknown argument '$1'; see the usage at the top of $0" >&2
      exit 2
      ;;
  esac
  shift 2 || { echo "bench_load_sweep: $1 needs a value" >&2; exit 2; }
done
if [ ! -x "$strider" ]; then
  echo "bench_load_sweep: no strider program at $strider: build it (scripts/build.sh) or pass --strider" >&2
  exit 2
fi
command -v gnuplot > /dev/null || {
  echo "bench_load_sweep: gnuplot is missing: bash scripts/install-deps.sh strider" >&2
  exit 2
}
mkdir -p "$out"
jsonl=$out/sweep.jsonl
: > "$jsonl"
{
  echo "strider bench load sweep, $(date -u '+%Y-%m-%d %H:%M UTC') on $(nproc) cores"
  echo "workers: $workers; populations: $populations; hidden: $hidden; generations: $generations"
  [ -n "$label" ] && echo "$label"
} > "$out/sweep.txt"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

total=0
for h in $hidden; do for p in $populations; do for w in $workers; do total=$((total + 1)); done; done; done
k=0
for h in $hidden; do
  for p in $populations; do
    for w in $workers; do
      k=$((k + 1))
      echo "[$k/$total] $w workers, population $p, hidden $h ..." >&2
      if ! "$strider" bench load --workers "$w" --population "$p" --hidden "$h" \
        --generations "$generations" --out "$scratch/run" --jsonl "$jsonl" \
        > "$scratch/out.txt" 2>&1; then
        if grep -q DROPPED "$scratch/out.txt"; then
          grep DROPPED "$scratch/out.txt" | sed 's/^/    /' >&2
        else
          echo "    could not run:" >&2
          sed 's/^/    /' "$scratch/out.txt" >&2
        fi
      fi
      grep -E "busy|RSS" "$scratch/out.txt" | sed 's/^/  /' >&2 || true
    done
  done
done

# One table a (population, parameters): workers busy wall peak MB/gen.
plots_busy="" plots_mem="" plots_bytes=""
n=0
for p in $populations; do
  for params in $(sed -nE 's/.*"params":([0-9]+).*/\1/p' "$jsonl" | sort -un); do
    dat=$out/sweep-p$p-n$params.dat
    grep -E "\"population\":$p,\"params\":$params," "$jsonl" |
      sed -E 's/.*"workers":([0-9]+).*"busy_ms":([0-9.eE+-]+).*"wall_ms":([0-9.eE+-]+).*"peak_mb":([0-9.eE+-]+).*"bytes_per_gen":([0-9.eE+-]+).*/\1 \2 \3 \4 \5/' \
        > "$dat" || true
    [ -s "$dat" ] || { rm -f "$dat"; continue; }
    n=$((n + 1))
    t="pop $p, $params params"
    plots_busy+="${plots_busy:+, }'$dat' using 1:2 with linespoints lc $n title '$t'"
    plots_mem+="${plots_mem:+, }'$dat' using 1:4 with linespoints lc $n title '$t'"
    plots_bytes+="${plots_bytes:+, }'$dat' using 1:(\$5/1e6) with linespoints lc $n title '$t'"
  done
done
if [ "$n" -eq 0 ]; then
  echo "bench_load_sweep: no run produced figures; see the messages above" >&2
  exit 1
fi
gnuplot <<GNUPLOT
set terminal pngcairo size 1500,500 font ",10"
set output '$out/sweep.png'
set multiplot layout 1,3 title "$(head -1 "$out/sweep.txt")$( [ -n "$label" ] && echo "; $label")"
set logscale x
set xlabel 'simulated workers'
set key top left
set grid
set ylabel 'coordinator busy ms per generation'
plot $plots_busy
set ylabel 'coordinator peak RSS, MB'
plot $plots_mem
set ylabel 'MB on the wire per generation'
plot $plots_bytes
unset multiplot
GNUPLOT
echo "wrote $jsonl and $out/sweep.png" >&2
