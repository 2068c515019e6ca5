#!/usr/bin/env bash
# Sourced by the scripts that configure CMake (build.sh, quickstart.sh,
# fuzz.sh, the tests that configure a tree of their own): sets
# STRIDER_OFFLINE_CMAKE_ARGS to point CMake's FetchContent at a local copy of
# pybox2d 2.3.10's release when one sits beside the clone
# (../shared/third_party/pybox2d-2.3.10, as on this project's machines and in
# CI), so that the build needs no network. Without it, CMake downloads the
# release and checks its SHA256 (env/box2d.cmake). STRIDER_PYBOX2D_DIR names
# another copy; STRIDER_PYBOX2D_DIR=download forces the download.
strider_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
STRIDER_OFFLINE_CMAKE_ARGS=()
pybox2d_dir=${STRIDER_PYBOX2D_DIR:-$strider_root/../shared/third_party/pybox2d-2.3.10}
if [ "$pybox2d_dir" != download ] && [ -f "$pybox2d_dir/Box2D/Box2D.h" ]; then
  STRIDER_OFFLINE_CMAKE_ARGS+=("-DFETCHCONTENT_SOURCE_DIR_PYBOX2D=$(cd "$pybox2d_dir" && pwd)")
fi
unset strider_root pybox2d_dir
