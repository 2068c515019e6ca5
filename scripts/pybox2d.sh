#!/usr/bin/env bash
# Builds pybox2d 2.3.10 (the Box2D that the reference, Gymnasium's
# BipedalWalker, runs on) from its source tree into a cache folder, for the
# tests that run the real Gymnasium beside strider
# (python/tests/test_gymnasium_parity.py).
#   bash scripts/pybox2d.sh [CACHE_DIR] [SOURCE_DIR]
# CACHE_DIR: default build/pybox2d (beside this script's checkout).
# SOURCE_DIR: default $STRIDER_SHARED_DIR/third_party/pybox2d-2.3.10, else
#   ../shared/third_party/pybox2d-2.3.10 beside the checkout. Never written to:
#   the build runs on a copy inside CACHE_DIR.
# PYTHON: the interpreter to build for (default python3); the module is built
#   for its version and headers, so pass the one that will import it.
# The last line of stdout is the folder to put on sys.path (it holds the
# package `Box2D`). Progress goes to stderr. A second call finds the finished
# build and returns at once; concurrent calls serialise on a lock (flock).
# Exit status: 0 built (or found), 2 a prerequisite is missing (the message
# says which: the source tree, swig, python3-dev, setuptools, a C++ compiler),
# 1 the build itself failed.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cache=${1:-$root/build/pybox2d}
if [ -n "${2:-}" ]; then
  src=$2
elif [ -n "${STRIDER_SHARED_DIR:-}" ]; then
  src=$STRIDER_SHARED_DIR/third_party/pybox2d-2.3.10
else
  src=$root/../shared/third_party/pybox2d-2.3.10
fi
python=${PYTHON:-python3}

log() { echo "pybox2d.sh: $*" >&2; }
missing() { log "cannot build pybox2d: $*"; exit 2; }

# check_prerequisites: exits 2 naming the first thing the build lacks.
check_prerequisites() {
  if [ ! -f "$src/setup.py" ] || [ ! -f "$src/Box2D/Box2D.i" ]; then
    missing "the pybox2d 2.3.10 source tree is missing ($src has no setup.py and" \
            "Box2D/Box2D.i; set STRIDER_SHARED_DIR or pass SOURCE_DIR)"
  fi
  command -v "$python" >/dev/null || missing "the Python interpreter '$python' is missing"
  command -v swig >/dev/null || missing "swig is missing (apt-get install swig)"
  "$python" -c 'import os, sys, sysconfig
sys.exit(not os.path.exists(os.path.join(sysconfig.get_paths()["include"], "Python.h")))' ||
    missing "python3-dev is missing: no Python.h for $python (apt-get install python3-dev)"
  "$python" -c "import setuptools" 2>/dev/null ||
    missing "setuptools is missing for $python (apt-get install python3-setuptools)"
  command -v "${CXX:-c++}" >/dev/null ||
    missing "no C++ compiler (${CXX:-c++}; apt-get install g++)"
}

# The build of one interpreter's ABI (cpython-311-x86_64-linux-gnu, ...).
abi_tag() {
  "$python" -c 'import sysconfig; print(sysconfig.get_config_var("SOABI"))'
}

# import_check LIB: LIB holds a Box2D that imports and is 2.3.10.
import_check() {
  PYTHONPATH='' "$python" -c "import sys; sys.path.insert(0, sys.argv[1]); import Box2D
assert Box2D.__version__ == '2.3.10', Box2D.__version__" "$1" >/dev/null 2>&1
}

# build WORK: copies the source tree into WORK and builds the extension there;
# prints the lib folder. Python's own compiler flags (sysconfig: -O2 ...), as
# pip builds pybox2d: CFLAGS and the like from the caller's environment would
# change Box2D's floating-point bits (-march=native brings FMA), so they go.
build() {
  local work=$1
  rm -rf "$work"
  mkdir -p "$work"
  cp -R --no-preserve=mode,ownership "$src/." "$work/src"
  chmod -R u+w "$work/src"
  log "building pybox2d from $src in $work (about 30 s)"
  (cd "$work/src" &&
     env -u CFLAGS -u CXXFLAGS -u CPPFLAGS -u LDFLAGS -u PYTHONPATH \
       "$python" setup.py build_ext build >"$work/build.log" 2>&1) ||
    { tail -40 "$work/build.log" >&2; log "the build failed (log: $work/build.log)"; exit 1; }
  local built=("$work"/src/build/lib.*/Box2D/_Box2D*.so)
  if [ ! -f "${built[0]}" ]; then
    log "the build left no Box2D/_Box2D*.so under $work/src/build (log: $work/build.log)"
    exit 1
  fi
  dirname "$(dirname "${built[0]}")"
}

main() {
  mkdir -p "$cache"
  cache=$(cd "$cache" && pwd)
  exec 9>"$cache/.lock"
  flock 9
  local tag stamp lib
  command -v "$python" >/dev/null || missing "the Python interpreter '$python' is missing"
  tag=$(abi_tag)
  stamp=$cache/$tag.path
  if [ -f "$stamp" ] && lib=$(cat "$stamp") && import_check "$lib"; then
    echo "$lib"
    return
  fi
  check_prerequisites
  lib=$(build "$cache/$tag")
  import_check "$lib" || { log "the built Box2D in $lib does not import"; exit 1; }
  echo "$lib" >"$stamp"
  log "built: $lib"
  echo "$lib"
}

main
