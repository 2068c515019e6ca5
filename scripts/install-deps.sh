#!/usr/bin/env bash
# Installs exactly the Debian 12 packages strider needs to build and test.
# Idempotent: prints nothing and changes nothing when all are present.
# Run as root (or with sudo).
set -euo pipefail

PACKAGES=(
  g++ cmake ninja-build pkg-config   # toolchain
  libbox2d-dev                       # physics (Box2D 2.4.1)
  libcli11-dev                       # command line of `strider`
  nlohmann-json3-dev                 # golden files, --jsonl output
  libgtest-dev                       # tests
  libbenchmark-dev                   # bench/
  libeigen3-dev librandom123-dev     # common/: policy maths, counter-based Philox noise
  libprotobuf-dev protobuf-compiler  # proto/: wire messages and checkpoints
  libzmq3-dev cppzmq-dev             # proto/: ZeroMQ transport
  libspdlog-dev                      # logs of the coordinator and workers
  libtomlplusplus-dev                # run configuration files
  libisal-dev                        # CRC32C of TensorBoard event files (Intel ISA-L)
  libcairo2-dev                      # render/: 2-D drawing of episodes (Cairo)
  libgif-dev                         # render/: animated GIF encoding (giflib)
  gnuplot-nox                        # `strider plot`: learning curves (pngcairo terminal)
)
# fuzz/ under libFuzzer (scripts/fuzz.sh, run by scripts/test.sh): clang 14;
# libclang-rt-14-dev holds libFuzzer (libclang_rt.fuzzer-x86_64.a) and the
# ASan/UBSan runtimes. Not needed to build strider (STRIDER_DEPS=build).
FUZZ_PACKAGES=(clang-14 libclang-rt-14-dev)
[ "${STRIDER_DEPS:-all}" = build ] || PACKAGES+=("${FUZZ_PACKAGES[@]}")
# tests/container/: real containers through the compose file, without a
# Docker engine or a registry. Rootful podman (its Docker-compatible API
# serves docker-compose), runc (crun refuses hybrid cgroups), netavark and
# aardvark-dns (networks, service names; they need iptables), debootstrap
# (the base image), docker-compose 1.29 (honours --scale). The Dockerfile's
# build stage runs this script with STRIDER_DEPS=build: without them.
CONTAINER_TEST_PACKAGES=(podman runc netavark aardvark-dns iptables debootstrap docker-compose)
[ "${STRIDER_DEPS:-all}" = build ] || PACKAGES+=("${CONTAINER_TEST_PACKAGES[@]}")

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages: ${missing[*]}" >&2
  echo "install-deps: run this script as root (sudo bash scripts/install-deps.sh)" >&2
  exit 1
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
