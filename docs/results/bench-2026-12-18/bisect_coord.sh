#!/bin/bash
# git bisect run script: good (0) if coordinator busy median is like the base, bad (1) if slower.
cd "${WORKTREE:?a git worktree being bisected}"
export CCACHE_BASEDIR=/work CCACHE_DIR=/work/.ccache
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER_LAUNCHER=ccache >/dev/null 2>&1 || exit 125
nice ninja -C build strider >/tmp/bisect-build.log 2>&1 || exit 125
b=(); n=()
for i in 1 2 3 4 5 6 7; do
  b+=($(${BASELINE:?the strider binary built at 0d1efdc} bench coordinator --generations 30 2>&1 | grep -o 'busy [0-9.]*' | cut -d' ' -f2))
  n+=($(build/app/strider bench coordinator --generations 30 2>&1 | grep -o 'busy [0-9.]*' | cut -d' ' -f2))
done
mb=$(printf '%s\n' "${b[@]}" | sort -n | sed -n 4p); mn=$(printf '%s\n' "${n[@]}" | sort -n | sed -n 4p)
echo "$(git rev-parse --short HEAD) base $mb new $mn" >> "${LOG:-/tmp/bisect-coord.txt}"
python3 -c "import sys; sys.exit(0 if $mn < $mb*1.06 else 1)"
