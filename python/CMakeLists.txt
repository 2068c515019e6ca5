# The Python module `strider` (docs/python.md): pybind11 bindings of the
# walker, a vector environment stepped by C++ threads, and the trained
# policies, over the same static libraries as the `strider` program (they are
# position-independent: see the top-level CMakeLists.txt). Built only when
# Debian's Python 3.11 headers (python3-dev) and pybind11 (pybind11-dev) are
# present: scripts/install-deps.sh build installs them.
#
# Debian's /usr/bin/python3 by default, even when another python3 (pyenv)
# comes first on PATH; -DPython3_EXECUTABLE=... picks another 3.11.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
find_package(Python3 3.11 EXACT COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.10 CONFIG)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "strider Python module: not built (needs Python 3.11 with python3-dev, and "
                 "pybind11-dev: run scripts/install-deps.sh build)")
  return()
endif()

# The package in the build tree: build/python/strider/ holds the extension
# beside copies of python/strider/*.py, and build/python/ a copy of
# strider_gymnasium.py, so that PYTHONPATH=build/python imports it.
set(STRIDER_PY_DIR ${CMAKE_CURRENT_BINARY_DIR}/strider)
# NO_EXTRAS: no LTO (the libraries it links are not LTO objects) and no strip.
pybind11_add_module(strider_python MODULE NO_EXTRAS
  src/module.cc
  src/action_input.cc
  src/env_slot.cc
  src/frame_renderer.cc
  src/generator_state.cc
  src/single_env.cc
  src/step_pool.cc
  src/vector_env.cc
  src/policy.cc
)
set_target_properties(strider_python PROPERTIES
  OUTPUT_NAME _strider
  LIBRARY_OUTPUT_DIRECTORY ${STRIDER_PY_DIR})
target_include_directories(strider_python PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(strider_python PRIVATE strider_checkpoint_policy strider_render
                      strider_config strider_env Threads::Threads)

file(GLOB STRIDER_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/strider/*.py)
foreach(f ${STRIDER_PY_FILES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${STRIDER_PY_DIR}/${name} COPYONLY)
endforeach()
# Beside the package: the ids' registration, importable without strider
# (gymnasium's plugin hooks; see strider_gymnasium.py).
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/strider_gymnasium.py
               ${CMAKE_CURRENT_BINARY_DIR}/strider_gymnasium.py COPYONLY)

if(STRIDER_TESTS)
  add_subdirectory(tests)
endif()
