# strider_worker: the ES evaluator (episodes with an MLP or LSTM policy), the A3C
# learner, and the worker processes' connection loops.
add_library(strider_worker
  a3c_learner.cc
  episode_runner.cc
  unit_evaluator.cc
)
# The connection loops; the fuzz build (STRIDER_FUZZ) does not compile them.
if(NOT STRIDER_FUZZ)
  target_sources(strider_worker PRIVATE a3c_worker.cc es_worker.cc server_link.cc)
endif()
target_include_directories(strider_worker PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(strider_worker PUBLIC strider_env strider_config strider_proto strider_run
                      strider_metrics spdlog::spdlog Threads::Threads)

# A checkpoint read as a policy, and its episodes: `evaluate`, `render` and the
# Python module (python/) share it, without the rest of the program.
add_library(strider_checkpoint_policy checkpoint_policy.cc)
target_include_directories(strider_checkpoint_policy PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(strider_checkpoint_policy PUBLIC strider_run strider_worker)
