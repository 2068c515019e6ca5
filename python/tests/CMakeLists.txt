# The Python module's tests: pytest (python3-pytest) on Debian's Python, one
# CTest entry per file, importing the module from the build tree.
foreach(name env vector policy pip_install)
  add_test(NAME Python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(Python.${name} PROPERTIES
    TIMEOUT 120
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;STRIDER_BINARY=$<TARGET_FILE:strider>;STRIDER_SOURCE_DIR=${PROJECT_SOURCE_DIR};STRIDER_SHARED_DIR=${STRIDER_SHARED_DIR};STRIDER_BUILD_DIR=${PROJECT_BINARY_DIR}")
endforeach()
