cmake_minimum_required(VERSION 3.25)
project(strider VERSION 0.1.0 LANGUAGES CXX)

# strider: BipedalWalker (normal + hardcore) on Box2D 2.3 (the reference's),
# trained with ES and A3C over ZeroMQ. One library per top-level folder; the `strider` program in app/.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# ccache, where installed (the `build` package set): a fresh clone on a machine
# that built strider before (CI's) recompiles only what changed. Paths are
# hashed relative to the clone (CCACHE_BASEDIR), so another folder hits too.
option(STRIDER_CCACHE "Compile through ccache when it is installed" ON)
find_program(STRIDER_CCACHE_PROGRAM ccache)
if(STRIDER_CCACHE AND STRIDER_CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} ${STRIDER_CCACHE_PROGRAM})
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The environment's own arithmetic must round exactly as the reference does
# (docs/parity.md): no fused multiply-add contraction, no fast-math.
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
                    -ffp-contract=off -fno-fast-math)

# Position-independent code everywhere, so that the same static libraries link
# into the Python module (python/) without a second compiled copy. Debian's gcc
# builds PIE executables anyway; -fno-semantic-interposition keeps the calls
# inside a library direct and inlinable as they are in a PIE
# (docs/python.md#position-independent-code measures `strider bench env`).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)

# STRIDER_WERROR: a new warning fails the build (CI: scripts/test.sh turns it
# on). The flag reaches only the targets defined here: imported libraries are
# not compiled, system headers are included with -isystem, protoc's output is
# compiled with -w. (A warning GCC reports inside a system header about our own
# code inlined there still counts: see common/policy_network.cc.)
option(STRIDER_WERROR "Treat warnings in strider's own code as errors" OFF)
if(STRIDER_WERROR)
  add_compile_options(-Werror)
endif()

# STRIDER_FUZZ: only the fuzz targets (fuzz/) and the libraries they need,
# instrumented for libFuzzer with ASan and UBSan; needs clang (scripts/fuzz.sh).
option(STRIDER_FUZZ "Build the libFuzzer targets in fuzz/ only (clang)" OFF)
if(STRIDER_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every library comes from a Debian 12 package (scripts/install-deps.sh), but
# one: Box2D 2.3, the reference's physics, fetched as pybox2d 2.3.10's release
# and built with flags of its own (env/box2d.cmake).
include(env/box2d.cmake)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3.11 REQUIRED CONFIG)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Protobuf 3.21 REQUIRED)
find_package(Threads REQUIRED)
find_package(cppzmq 4.9 REQUIRED CONFIG)
find_package(spdlog 1.10 REQUIRED CONFIG)
find_package(tomlplusplus 3.3 REQUIRED CONFIG)
# /metrics in Prometheus' text format (metrics/): its core and pull (civetweb) parts.
find_package(prometheus-cpp REQUIRED CONFIG)  # 1.0 in Debian 12 (its config has no version)
# CRC32C of TensorBoard event files: Intel's ISA-L ships only a pkg-config file.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ISAL REQUIRED IMPORTED_TARGET libisal)

# STRIDER_TESTS=OFF builds only what `strider` needs, without GoogleTest and
# Google Benchmark (scripts/quickstart.sh on a fresh build folder; the
# Dockerfile). The tests, bench_env and the fuzz corpus replays need them.
option(STRIDER_TESTS "Build the tests, bench_env and the fuzz corpus replays" ON)
if(STRIDER_TESTS)
  find_package(GTest REQUIRED CONFIG)
  find_package(benchmark REQUIRED CONFIG)
endif()

add_subdirectory(base)
add_subdirectory(common)
add_subdirectory(env)
add_subdirectory(config)
add_subdirectory(proto)
add_subdirectory(metrics)
add_subdirectory(run)
add_subdirectory(worker)
add_subdirectory(coordinator)
if(STRIDER_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()
add_subdirectory(parity)
add_subdirectory(render)
add_subdirectory(relay)
add_subdirectory(app)
add_subdirectory(bench)

if(STRIDER_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(fuzz)  # the fuzz targets replaying their corpus
endif()

# STRIDER_PYTHON: the Python module (python/), when Debian's Python 3.11
# headers and pybind11 are present (the `build` package set); after
# enable_testing, as its pytest files are CTest entries.
option(STRIDER_PYTHON "Build the Python module if python3-dev and pybind11-dev are found" ON)
if(STRIDER_PYTHON)
  add_subdirectory(python)
endif()
