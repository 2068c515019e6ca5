# Fails, listing the files, if any C++ source of the project differs from
# what clang-format makes of it with the project's .clang-format.
file(GLOB_RECURSE sources RELATIVE ${ROOT}
     ${ROOT}/app/*.cc ${ROOT}/app/*.h ${ROOT}/bench/*.cc ${ROOT}/bench/*.h
     ${ROOT}/common/*.cc ${ROOT}/common/*.h ${ROOT}/coordinator/*.cc ${ROOT}/coordinator/*.h
     ${ROOT}/env/*.cc ${ROOT}/env/*.h ${ROOT}/fuzz/*.cc ${ROOT}/fuzz/*.h
     ${ROOT}/proto/*.cc ${ROOT}/proto/*.h ${ROOT}/python/src/*.cc ${ROOT}/python/src/*.h
     ${ROOT}/parity/*.cc ${ROOT}/parity/*.h ${ROOT}/render/*.cc ${ROOT}/render/*.h
     ${ROOT}/run/*.cc ${ROOT}/run/*.h ${ROOT}/tests/*.cc ${ROOT}/tests/*.h
     ${ROOT}/worker/*.cc ${ROOT}/worker/*.h)
# One clang-format for all the files (a process per file took 40 s on 2
# cores); only if some file differs, one per file to name them.
execute_process(COMMAND ${CLANG_FORMAT} --dry-run --Werror ${sources}
                WORKING_DIRECTORY ${ROOT} RESULT_VARIABLE all_rc OUTPUT_QUIET ERROR_QUIET)
set(bad "")
if(NOT all_rc EQUAL 0)
  foreach(f ${sources})
    execute_process(COMMAND ${CLANG_FORMAT} --dry-run --Werror ${ROOT}/${f}
                    RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
    if(NOT rc EQUAL 0)
      list(APPEND bad ${f})
    endif()
  endforeach()
  if(NOT bad)
    message(FATAL_ERROR "clang-format failed (exit ${all_rc}) on the whole tree; run it by hand")
  endif()
endif()
if(bad)
  string(REPLACE ";" "\n  " list "${bad}")
  message(FATAL_ERROR "not formatted (run clang-format -i on them):\n  ${list}")
endif()
list(LENGTH sources n)
message(STATUS "${n} files follow .clang-format")
