# strider_child_process: spawn a program with its output in a log, wait for
# it with a deadline. Dependency-free: `strider plot`, the benchmarks and the
# tests' Process all start their children through it.
add_library(strider_child_process child_process.cc)
target_include_directories(strider_child_process PUBLIC ${PROJECT_SOURCE_DIR})

# strider_bench: the measurement code behind `strider bench ...`.
add_library(strider_bench env_bench.cc cluster_bench.cc load_bench.cc hoard_bench.cc
            a3c_bench.cc local_a3c.cc)
target_include_directories(strider_bench PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(strider_bench PUBLIC strider_env strider_coordinator strider_worker strider_proto
                      strider_child_process nlohmann_json::nlohmann_json)

# Google Benchmark microbenchmarks of the environment's parts and of the ES update.
if(STRIDER_TESTS)
  add_executable(bench_env bench_env.cc)
  target_link_libraries(bench_env PRIVATE strider_env benchmark::benchmark)
  add_executable(bench_zmq_connection_memory zmq_connection_memory.cc)
  target_link_libraries(bench_zmq_connection_memory PRIVATE cppzmq)
  add_executable(bench_es bench_es.cc)
  target_link_libraries(bench_es PRIVATE strider_common benchmark::benchmark)
endif()

# strider's BipedalWalker against EnvPool's on the same Box2D 2.3 (issue 25):
# only with -DSTRIDER_ENVPOOL_DIR=<an EnvPool source tree>, whose two walker
# files are compiled here against stand-ins for its core and OpenCV
# (envpool_stubs/); docs/benchmarks.md#envpool.
set(STRIDER_ENVPOOL_DIR "" CACHE PATH "An EnvPool source tree, for bench_envpool_walker")
if(STRIDER_ENVPOOL_DIR)
  add_executable(bench_envpool_walker envpool_walker.cc
                 ${STRIDER_ENVPOOL_DIR}/envpool/box2d/bipedal_walker_env.cc
                 ${STRIDER_ENVPOOL_DIR}/envpool/box2d/utils.cc)
  target_include_directories(bench_envpool_walker PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/envpool_stubs)
  target_include_directories(bench_envpool_walker SYSTEM PRIVATE ${STRIDER_ENVPOOL_DIR})
  set_source_files_properties(${STRIDER_ENVPOOL_DIR}/envpool/box2d/bipedal_walker_env.cc
                              ${STRIDER_ENVPOOL_DIR}/envpool/box2d/utils.cc
                              PROPERTIES COMPILE_OPTIONS "-w")
  target_link_libraries(bench_envpool_walker PRIVATE strider_env strider_box2d)
endif()
