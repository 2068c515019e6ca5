# fuzz/: one fuzz target per decoder of untrusted input (the coordinator's and
# the workers' messages, checkpoints, config files, TensorBoard event files,
# and A3C's: fuzz/a3c_fuzz.cc). Each defines fuzz::OneInput (fuzz_support.h);
# fuzz_entry.cc is the entry point of them all.
# With STRIDER_FUZZ=ON (clang; scripts/fuzz.sh) they are libFuzzer programs
# under ASan and UBSan. Otherwise they are linked with a replay driver
# (replay_main.cc) and replay their seed corpus as CTest tests: the seeds that
# fuzz_seeds writes from the current schemas, plus fuzz/corpus/<target>/
# (checked-in text seeds and every input that once found a bug).
set(STRIDER_FUZZ_TARGETS wire_coordinator wire_worker checkpoint config tfrecord a3c)

add_executable(fuzz_seeds make_seeds.cc)
target_link_libraries(fuzz_seeds PRIVATE strider_coordinator strider_run)

set(all fuzz_seeds)
foreach(t ${STRIDER_FUZZ_TARGETS})
  if(STRIDER_FUZZ)
    add_executable(fuzz_${t} ${t}_fuzz.cc fuzz_entry.cc)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${t} ${t}_fuzz.cc fuzz_entry.cc replay_main.cc)
    target_compile_options(fuzz_${t} PRIVATE -O1)  # it only replays the corpus
  endif()
  target_link_libraries(fuzz_${t} PRIVATE strider_coordinator strider_run strider_worker)
  list(APPEND all fuzz_${t})
endforeach()
# It checks what the reader kept against toml++'s own parse of the input.
target_link_libraries(fuzz_config PRIVATE tomlplusplus::tomlplusplus)
add_custom_target(fuzz_all DEPENDS ${all})

if(NOT STRIDER_FUZZ)
  set(seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds)
  add_test(NAME Fuzz.WritesSeeds COMMAND fuzz_seeds ${seeds})
  set_tests_properties(Fuzz.WritesSeeds PROPERTIES FIXTURES_SETUP fuzz_seeds)
  foreach(t ${STRIDER_FUZZ_TARGETS})
    add_test(NAME Fuzz.${t}.ReplaysCorpus
             COMMAND fuzz_${t} ${seeds}/${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
    set_tests_properties(Fuzz.${t}.ReplaysCorpus PROPERTIES FIXTURES_REQUIRED fuzz_seeds)
  endforeach()
endif()
