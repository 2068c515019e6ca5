#!/usr/bin/env bash
# Box2D 2.3's objects keep the reference's bits whatever flags a user passes
# (env/box2d.cmake, docs/parity.md#box2d-23): the main build's library holds
# no FMA, AVX (ymm) or AVX-512 (zmm) instruction; a throwaway tree configured
# with hostile flags (-march=native -mavx2 -mfma -O3 -ffast-math) builds
# strider_box2d alone into the very same machine code, instruction for
# instruction; and each Box2D object's command line there ends with
# strider's own options.
#   bash tests/box2d_flags_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1
build=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# check LIBRARY WHAT: no fused multiply-add, AVX or AVX-512 instruction.
check() {
  local lib=$1 what=$2
  [ -f "$lib" ] || { echo "FAIL: $lib not found ($what)"; exit 1; }
  local bad
  bad=$(objdump -d --no-show-raw-insn "$lib" | grep -E '\bv?f(n)?m(add|sub)|vfmaddsub|vfmsubadd|%ymm|%zmm' | head -5 || true)
  if [ -n "$bad" ]; then
    echo "FAIL: $what: Box2D objects hold FMA/AVX instructions, whose roundings are not the reference's:"
    echo "$bad"
    exit 1
  fi
  local n
  n=$(objdump -d --no-show-raw-insn "$lib" | grep -cE '\b(mulss|addss|subss)\b')
  [ "$n" -gt 1000 ] || { echo "FAIL: $what: only $n scalar SSE float instructions: not Box2D?"; exit 1; }
  echo "ok: $what: no FMA, AVX or AVX-512 instruction ($n scalar SSE float operations)"
}

check "$build/libstrider_box2d.a" "the main build"

source "$src/scripts/offline-sources.sh"
cmake -S "$src" -B "$work/hostile" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSTRIDER_TESTS=OFF \
  -DSTRIDER_PYTHON=OFF -DSTRIDER_CCACHE=OFF "${STRIDER_OFFLINE_CMAKE_ARGS[@]}" \
  "-DCMAKE_CXX_FLAGS=-march=native -mavx2 -mfma -O3 -ffast-math" >"$work/configure.log" 2>&1 || {
  cat "$work/configure.log"
  echo "FAIL: configuring a tree with hostile flags"
  exit 1
}
cmake --build "$work/hostile" --target strider_box2d -- -j"$(nproc)" >"$work/build.log" 2>&1 || {
  tail -30 "$work/build.log"
  echo "FAIL: building strider_box2d with hostile flags"
  exit 1
}
check "$work/hostile/libstrider_box2d.a" "a build with -march=native -mavx2 -mfma -O3 -ffast-math"
# The same instructions as the main build's (addresses and the archive's name aside).
disassemble() {
  objdump -d --no-show-raw-insn "$1" | sed -E 's/^ *[0-9a-f]+:[[:space:]]*//; s/[0-9a-f]+ <[^>]*>/ADDR/g' |
    grep -v -e 'file format' -e '^In archive' -e '^$'
}
disassemble "$build/libstrider_box2d.a" >"$work/main.dis"
disassemble "$work/hostile/libstrider_box2d.a" >"$work/hostile.dis"
if ! diff -q "$work/main.dis" "$work/hostile.dis" >/dev/null; then
  diff "$work/main.dis" "$work/hostile.dis" | head -20
  echo "FAIL: with the hostile flags Box2D compiles to other instructions than the main build's"
  exit 1
fi
echo "ok: the hostile build's Box2D is the main build's, instruction for instruction ($(wc -l <"$work/main.dis") lines)"

# Each Box2D object's command: strider's options come after the user's.
python3 - "$work/hostile/compile_commands.json" <<'PY'
import json, sys
want = ["-O2", "-fno-fast-math", "-ffp-contract=off", "-march=x86-64", "-mno-avx", "-mno-fma"]
n = 0
for e in json.load(open(sys.argv[1])):
    if "/box2d-2.3/Box2D/" not in e["file"]:
        continue
    args = e["command"].split()
    n += 1
    for flag in want:
        if flag not in args:
            sys.exit(f"FAIL: {e['file']}: {flag} missing from its command")
    # After the user's -march=native, -mfma, -O3 and -ffast-math.
    for user, ours in (("-march=native", "-march=x86-64"), ("-mfma", "-mno-fma"),
                       ("-O3", "-O2"), ("-ffast-math", "-fno-fast-math")):
        if user in args and len(args) - 1 - args[::-1].index(user) > args.index(ours):
            sys.exit(f"FAIL: {e['file']}: the user's {user} comes after strider's {ours}")
if n < 40:
    sys.exit(f"FAIL: only {n} Box2D objects in compile_commands.json")
print(f"ok: {n} Box2D objects compiled with strider's flags after the user's")
PY
