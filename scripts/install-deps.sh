#!/usr/bin/env bash
# Installs the Debian 12 packages strider needs, one list per purpose (the
# only place they are listed):
#
#   bash scripts/install-deps.sh [strider|build|all]    (default: all)
#   bash scripts/install-deps.sh --list [strider|build|all]
#
#   strider  build and run the `strider` program (README command 1,
#            scripts/quickstart.sh; the Dockerfile's build stage)
#   build    the same plus the tests and benchmarks (the whole CMake tree)
#   all      the same plus the fuzzers and the container test (README
#            command 2, scripts/test.sh, CI)
#
# STRIDER_DEPS=SET does the same as the argument. --list prints the set's
# packages, one a line, and installs nothing (tests/process/strider_packages_test.sh
# checks that `strider` covers everything the `strider` target is built from).
# Idempotent: prints nothing and changes nothing when all are present. Run as
# root (or with sudo).
set -euo pipefail

# To build and run `strider`. Its build (CMake with -DSTRIDER_TESTS=OFF)
# needs every one of these: add a package here when the `strider` target
# starts to use it.
STRIDER_PACKAGES=(
  g++ cmake ninja-build pkg-config   # toolchain
  libcli11-dev                       # command line of `strider`
  nlohmann-json3-dev                 # golden files, --jsonl output
  libeigen3-dev librandom123-dev     # common/: policy maths, counter-based Philox noise
  libprotobuf-dev protobuf-compiler  # proto/: wire messages and checkpoints
  libzmq3-dev cppzmq-dev             # proto/: ZeroMQ transport
  libspdlog-dev                      # logs of the coordinator and workers
  libtomlplusplus-dev                # run configuration files
  libisal-dev                        # CRC32C of TensorBoard event files (Intel ISA-L)
  prometheus-cpp-dev                 # metrics/: /metrics in Prometheus text format (civetweb)
  libcairo2-dev                      # render/: 2-D drawing of episodes (Cairo)
  libgif-dev                         # render/: animated GIF encoding (giflib)
  gnuplot-nox                        # `strider plot`: learning curves (pngcairo terminal)
)
# The rest of the CMake tree (STRIDER_TESTS=ON, the default).
TEST_PACKAGES=(
  libgtest-dev                       # tests/
  libbenchmark-dev                   # bench/bench_env
  slurmctld slurmd slurm-client munge  # tests/slurm/: a Slurm cluster of the test's own
  python3-dev pybind11-dev           # python/: the module (built only when both are there)
  python3-numpy python3-pytest       # python/: its arrays and its tests
  python3-pip python3-venv           # python/tests: the offline pip install into a venv
  python3-cloudpickle python3-typing-extensions  # python/tests: the real Gymnasium imports (AsyncVectorEnv pickles with cloudpickle)
  swig python3-pygame                # python/tests: pybox2d 2.3.10 built, and Gymnasium's box2d package imported, to run the real Gymnasium
  ccache                             # recompiles only what changed, across clones (CMakeLists.txt)
)
# fuzz/ under libFuzzer (scripts/fuzz.sh, run by scripts/test.sh): clang 14;
# libclang-rt-14-dev holds libFuzzer (libclang_rt.fuzzer-x86_64.a) and the
# ASan/UBSan runtimes.
FUZZ_PACKAGES=(clang-14 libclang-rt-14-dev)
# tests/container/: real containers through the compose file, without a
# Docker engine or a registry. Rootful podman (its Docker-compatible API
# serves docker-compose), runc (crun refuses hybrid cgroups), netavark and
# aardvark-dns (networks, service names; they need iptables), debootstrap
# (the base image), docker-compose 1.29 (honours --scale).
CONTAINER_TEST_PACKAGES=(podman runc netavark aardvark-dns iptables debootstrap docker-compose)

list=false
if [ "${1:-}" = --list ]; then
  list=true
  shift
fi
set_name=${1:-${STRIDER_DEPS:-all}}
case "$set_name" in
  strider) PACKAGES=("${STRIDER_PACKAGES[@]}") ;;
  build) PACKAGES=("${STRIDER_PACKAGES[@]}" "${TEST_PACKAGES[@]}") ;;
  all)
    PACKAGES=("${STRIDER_PACKAGES[@]}" "${TEST_PACKAGES[@]}" "${FUZZ_PACKAGES[@]}"
      "${CONTAINER_TEST_PACKAGES[@]}")
    ;;
  *)
    echo "install-deps: unknown package set '$set_name': use strider, build or all" >&2
    exit 2
    ;;
esac
if $list; then
  printf '%s\n' "${PACKAGES[@]}"
  exit 0
fi

# One dpkg-query for them all (one per package took seconds on a busy machine).
# (It fails when one of them is unknown to dpkg: that one is missing.)
installed=" $({ dpkg-query -W -f='${db:Status-Abbrev}|${Package}\n' "${PACKAGES[@]}" 2>/dev/null ||
  true; } | awk -F'|' '$1 ~ /^ii/ { printf "%s ", $2 }')"
missing=()
for p in "${PACKAGES[@]}"; do
  [[ "$installed" == *" $p "* ]] || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages: ${missing[*]}" >&2
  echo "install-deps: run this script as root (sudo bash scripts/install-deps.sh $set_name)" >&2
  exit 1
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
