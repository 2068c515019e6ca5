# Box2D 2.3 exactly as the reference runs it: the C++ sources of pybox2d
# 2.3.10's release (the Box2D that Gymnasium's BipedalWalker steps through
# pybox2d), fetched by URL and checked by hash, built as the static library
# `strider_box2d` with flags of its own (docs/parity.md#box2d-23).
#
# Offline, CMake's own FETCHCONTENT_SOURCE_DIR_PYBOX2D names a folder holding
# that release's tree (no download, no hash check); scripts/cmake-args.sh
# sets it when ../shared/third_party/pybox2d-2.3.10 exists.
#
# Only Box2D/{Collision,Common,Dynamics} and Box2D/Box2D.h are built, not the
# SWIG wrapper. pybox2d's b2Settings.h turns on USE_EXCEPTIONS, which makes
# b2Assert throw a Python exception and includes <Python.h>; as EnvPool does,
# strider builds a copy with that one line removed (b2Assert is then
# assert(), off in Release). Nothing else of the sources is changed.
include(FetchContent)

set(STRIDER_PYBOX2D_URL "https://github.com/pybox2d/pybox2d/archive/refs/tags/2.3.10.tar.gz"
    CACHE STRING "pybox2d 2.3.10's release tarball (its C++ Box2D is the reference's physics)")
set(STRIDER_PYBOX2D_SHA256 "5471722f290b7285dcbdee9bef61d1cb424e5a610fa6e19e9ddeb854c7e3b937")

FetchContent_Declare(pybox2d
  URL "${STRIDER_PYBOX2D_URL}"
  URL_HASH SHA256=${STRIDER_PYBOX2D_SHA256}
  DOWNLOAD_EXTRACT_TIMESTAMP TRUE)
FetchContent_GetProperties(pybox2d)
if(NOT pybox2d_POPULATED)
  if(NOT FETCHCONTENT_SOURCE_DIR_PYBOX2D)
    message(STATUS "Box2D 2.3: fetching pybox2d 2.3.10 from ${STRIDER_PYBOX2D_URL} "
                   "(offline: -DFETCHCONTENT_SOURCE_DIR_PYBOX2D=<its unpacked tree>)")
  endif()
  FetchContent_Populate(pybox2d)
endif()

set(_box2d_in "${pybox2d_SOURCE_DIR}/Box2D")
if(NOT EXISTS "${_box2d_in}/Common/b2Settings.h" OR NOT EXISTS "${_box2d_in}/Box2D.h")
  message(FATAL_ERROR
    "Box2D 2.3: ${pybox2d_SOURCE_DIR} is not pybox2d 2.3.10's tree (no Box2D/Box2D.h or "
    "Box2D/Common/b2Settings.h). Point FETCHCONTENT_SOURCE_DIR_PYBOX2D at the unpacked release "
    "(its top folder pybox2d-2.3.10/), or unset it to download it.")
endif()

# The copy that is compiled: the sources as they are, b2Settings.h without
# USE_EXCEPTIONS. configure_file rewrites a file only when it changed, so a
# second configure rebuilds nothing.
set(_box2d_root "${CMAKE_BINARY_DIR}/box2d-2.3")
file(GLOB_RECURSE _box2d_files RELATIVE "${_box2d_in}"
     "${_box2d_in}/Collision/*.h" "${_box2d_in}/Collision/*.cpp"
     "${_box2d_in}/Common/*.h" "${_box2d_in}/Common/*.cpp"
     "${_box2d_in}/Dynamics/*.h" "${_box2d_in}/Dynamics/*.cpp")
list(APPEND _box2d_files Box2D.h)
set(_box2d_sources "")
foreach(_f IN LISTS _box2d_files)
  if(_f STREQUAL "Common/b2Settings.h")
    file(READ "${_box2d_in}/${_f}" _settings)
    string(REPLACE "#define USE_EXCEPTIONS\n" "" _patched "${_settings}")
    if(_patched STREQUAL _settings)
      message(FATAL_ERROR "Box2D 2.3: ${_box2d_in}/${_f} has no '#define USE_EXCEPTIONS' line "
                          "to turn off: not pybox2d 2.3.10's b2Settings.h")
    endif()
    file(WRITE "${_box2d_root}/b2Settings.h.in" "${_patched}")
    configure_file("${_box2d_root}/b2Settings.h.in" "${_box2d_root}/Box2D/${_f}" COPYONLY)
  else()
    configure_file("${_box2d_in}/${_f}" "${_box2d_root}/Box2D/${_f}" COPYONLY)
  endif()
  if(_f MATCHES "\\.cpp$")
    list(APPEND _box2d_sources "${_box2d_root}/Box2D/${_f}")
  endif()
endforeach()
list(LENGTH _box2d_sources _box2d_count)
if(_box2d_count LESS 40)
  message(FATAL_ERROR "Box2D 2.3: only ${_box2d_count} .cpp files under ${_box2d_in}: "
                      "an incomplete tree")
endif()

add_library(strider_box2d STATIC ${_box2d_sources})
# <Box2D/Box2D.h>; SYSTEM, so that its headers' warnings do not reach -Werror.
target_include_directories(strider_box2d SYSTEM PUBLIC "${_box2d_root}")
# The reference's bits, whatever the rest of the build uses. pybox2d compiles
# these sources with -O2 for baseline x86-64 (SSE2). Measured on this machine
# kind (docs/parity.md#box2d-23): -O2 and -O3 give its bits, AVX2+FMA
# (-march=x86-64-v3) and AVX-512 (-march=native here) do not, even with
# -ffp-contract=off. These options come after CMAKE_CXX_FLAGS and the build
# type's on the command line, so they win over a user's -march=native,
# -mavx2, -mfma or -ffast-math; the directory's own options (warnings,
# -Werror) are replaced, not added to. tests/box2d_flags_test.sh checks the
# built objects: no FMA, AVX or AVX-512 instruction in them.
set(STRIDER_BOX2D_OPTIONS
  -O2 -w
  -fno-fast-math -fno-unsafe-math-optimizations -fno-associative-math -fno-reciprocal-math
  -fno-finite-math-only -fsigned-zeros -ftrapping-math -fmath-errno -fno-cx-limited-range
  -ffp-contract=off)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  # -march=x86-64 alone would not undo the ISA flags -march=native expands
  # to (SSE3 ... AVX-512): each family is turned off, down to SSE2.
  list(APPEND STRIDER_BOX2D_OPTIONS -march=x86-64 -mtune=generic -mfpmath=sse -mno-sse3 -mno-sse4a
       -mno-avx -mno-fma -mno-fma4 -mno-xop)
endif()
# A compiler that does not know an option (clang has no -fno-cx-limited-range,
# which is its default anyway) goes without it, and says so.
include(CheckCXXCompilerFlag)
set(_box2d_kept "")
foreach(_flag IN LISTS STRIDER_BOX2D_OPTIONS)
  string(MAKE_C_IDENTIFIER "STRIDER_CXX_HAS${_flag}" _var)
  check_cxx_compiler_flag("${_flag}" ${_var})
  if(${_var})
    list(APPEND _box2d_kept "${_flag}")
  else()
    message(STATUS "Box2D 2.3: ${CMAKE_CXX_COMPILER_ID} does not take ${_flag}; built without it")
  endif()
endforeach()
set(STRIDER_BOX2D_OPTIONS ${_box2d_kept})
set_target_properties(strider_box2d PROPERTIES
  COMPILE_OPTIONS "${STRIDER_BOX2D_OPTIONS}"
  INTERPROCEDURAL_OPTIMIZATION OFF
  POSITION_INDEPENDENT_CODE ON
  CXX_CLANG_TIDY "")
