# strider_envbench: the measurement code behind `strider bench env`.
add_library(strider_envbench env_bench.cc)
target_include_directories(strider_envbench PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(strider_envbench PUBLIC strider_env)

# Google Benchmark microbenchmarks of the environment's parts.
add_executable(bench_env bench_env.cc)
target_link_libraries(bench_env PRIVATE strider_env benchmark::benchmark)
