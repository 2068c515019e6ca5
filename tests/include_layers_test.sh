#!/usr/bin/env bash
# The include rule between folders (docs/architecture.md, "Layers"): every
# top-level folder has a rank, and a file may include the project's headers
# only from its own folder or from folders of a lower rank. Folders of one
# rank may not include each other, so the folders' include graph has no
# cycle. A folder missing from the table fails too, so that a new folder
# takes its place in the rule when it is made.
#
#   bash tests/include_layers_test.sh SOURCE_DIR
#
# Exits 1 naming each include that points the wrong way, its file and line,
# and the two ranks.
set -euo pipefail
cd "$1"

# rank folder: what each holds, lowest first (keep docs/architecture.md's table the same).
read -r -d '' LAYERS <<'EOF' || true
0 base         Status, StatusOr, enum name tables: includes nothing of the project's
1 env          the walker on Box2D 2.3
2 common       the training maths: networks, noise, ranks, optimisers, statistics
3 config       a run's configuration, its validation and size limits
4 proto        wire messages, codecs, conversions, CURVE
4 metrics      Prometheus counters
5 run          run folders, checkpoints, config files, logs
6 worker       the ES evaluator, the A3C learner, the worker processes
6 coordinator  the ES coordinator, the A3C server, the peer-serving loop
6 render       drawing walkers to PNG and GIF
6 parity       the Box2D parity harness
7 relay        the relay between networks
7 bench        the benchmarks' harnesses
8 app          the strider program's subcommands
9 python       the Python module
9 fuzz         the fuzz targets
9 tests        the tests
EOF

declare -A rank
while read -r r folder _; do
  rank[$folder]=$r
done <<<"$LAYERS"

status=0
checked=0
for dir in */; do
  folder=${dir%/}
  case "$folder" in build* | runs | docs | configs | deploy | docker | policies | scripts | metrics_out) continue ;; esac
  # Only folders that hold C++ count (docs, configs and the like include nothing).
  if ! find "$folder" -type f \( -name '*.h' -o -name '*.cc' -o -name '*.cpp' \) -print -quit |
    grep -q .; then
    continue
  fi
  if [[ -z "${rank[$folder]+x}" ]]; then
    echo "$folder/: a folder of C++ that tests/include_layers_test.sh does not rank;" \
      "add it to LAYERS (and docs/architecture.md) at the rank of what it includes + 1"
    status=1
    continue
  fi
  mine=${rank[$folder]}
  # file:line:#include "top/..."
  while IFS=: read -r file line text; do
    checked=$((checked + 1))
    target=$(sed -E 's/^[[:space:]]*#[[:space:]]*include[[:space:]]+"([^/"]+)\/.*/\1/' <<<"$text")
    [[ "$target" == "$folder" ]] && continue
    [[ -z "${rank[$target]+x}" ]] && continue  # not a project folder (a generated or system path)
    theirs=${rank[$target]}
    if ((theirs >= mine)); then
      echo "$file:$line: $folder/ (rank $mine) includes $target/ (rank $theirs):" \
        "${text#"${text%%[![:space:]]*}"}"
      echo "  a folder may include only lower-ranked ones; move what it needs down, or it up"
      status=1
    fi
  done < <(grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]+"[^/"]+/' "$folder" \
    --include='*.h' --include='*.cc' --include='*.cpp' || true)
done
if ((checked == 0)); then
  echo "no project includes found under $1: wrong source folder?"
  exit 1
fi
if ((status == 0)); then
  echo "$checked includes between and within folders, all pointing down"
fi
exit $status
