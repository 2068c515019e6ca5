# The Python module's tests: pytest (python3-pytest) on Debian's Python, one
# CTest entry per file, importing the module from the build tree.
set(strider_python_test_env
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;STRIDER_BINARY=$<TARGET_FILE:strider>;STRIDER_SOURCE_DIR=${PROJECT_SOURCE_DIR};STRIDER_SHARED_DIR=${STRIDER_SHARED_DIR};STRIDER_BUILD_DIR=${PROJECT_BINARY_DIR}")
# test_gymnasium.py and test_gymnasium_parity.py run the real Gymnasium
# (../shared/third_party) beside strider: its checker, vector wrappers,
# pickling, AsyncVectorEnv and the vector envs side by side, and every step of
# single envs bit for bit. The first of them to run builds pybox2d 2.3.10 into
# build/pybox2d (scripts/pybox2d.sh, about 40 s, once; the other waits on its
# lock); then about 12 s and 30 s of stepping on 2 cores.
foreach(name env vector policy pip_install gymnasium gymnasium_parity anchors)
  set(timeout 120)
  if(name MATCHES "^gymnasium|anchors")
    set(timeout 400)
  endif()
  add_test(NAME Python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(Python.${name} PROPERTIES
    TIMEOUT ${timeout}
    ENVIRONMENT "${strider_python_test_env}")
endforeach()
