# The Python module's tests: pytest (python3-pytest) on Debian's Python, one
# CTest entry per file, importing the module from the build tree.
set(strider_python_test_env
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;STRIDER_BINARY=$<TARGET_FILE:strider>;STRIDER_SOURCE_DIR=${PROJECT_SOURCE_DIR};STRIDER_SHARED_DIR=${STRIDER_SHARED_DIR};STRIDER_BUILD_DIR=${PROJECT_BINARY_DIR}")
foreach(name env vector policy pip_install)
  add_test(NAME Python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(Python.${name} PROPERTIES
    TIMEOUT 120
    ENVIRONMENT "${strider_python_test_env}")
endforeach()

# The real Gymnasium (../shared/third_party) beside strider, every step bit
# for bit. Its first run builds pybox2d 2.3.10 into build/pybox2d
# (scripts/pybox2d.sh, about 30 s); then about 30 s of stepping on 2 cores.
add_test(NAME Python.gymnasium_parity
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_gymnasium_parity.py)
set_tests_properties(Python.gymnasium_parity PROPERTIES
  TIMEOUT 400
  ENVIRONMENT "${strider_python_test_env}")
