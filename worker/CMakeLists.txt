# strider_worker: the ES evaluator (episodes with an MLP policy), the A3C
# learner, and the worker processes' connection loops.
add_library(strider_worker
  a3c_learner.cc
  a3c_worker.cc
  episode_runner.cc
  es_worker.cc
  server_link.cc
  unit_evaluator.cc
)
target_include_directories(strider_worker PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(strider_worker PUBLIC strider_env strider_common strider_proto
                      spdlog::spdlog Threads::Threads)
