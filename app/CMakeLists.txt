# The subcommands, their flags and their wiring: everything of the program
# but main(), as a library that the tests link (evaluate_test, curriculum_test,
# next_steps_test) instead of compiling app/ files again.
add_library(strider_app
  commands.cc
  stop_signals.cc
  a3c_evaluator.cc
  a3c_flags.cc
  cmd_bench.cc
  cmd_bench_a3c.cc
  cmd_bench_verify.cc
  cmd_compare.cc
  cmd_es.cc
  cmd_evaluate.cc
  cmd_select.cc
  exit_codes.cc
  cmd_health.cc
  cmd_inspect.cc
  cmd_mix.cc
  mixture_builder.cc
  cmd_seal.cc
  cmd_keygen.cc
  cmd_parity.cc
  cmd_plot.cc
  cmd_relay.cc
  cmd_render.cc
  cmd_rollout.cc
  curve_flags.cc
  metrics_flags.cc
  fall_table.cc
  es_flags.cc
  unit_referee.cc
  local_workers.cc
  next_steps.cc
  seed_range.cc
)
target_include_directories(strider_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(strider_app PUBLIC strider_checkpoint_policy strider_env strider_parity
                      strider_bench strider_coordinator strider_relay strider_run strider_worker strider_render
                      CLI11::CLI11 nlohmann_json::nlohmann_json)

# The one command-line program, with a subcommand per job.
add_executable(strider main.cc)
target_link_libraries(strider PRIVATE strider_app)
# In a build with the tests (STRIDER_TESTS=ON) the program reads the test
# hook STRIDER_TEST_WRITE_FAULT (main.cc, run/write_faults.h), so that the
# process-level tests fail its writes without root. The image and the
# quickstart build with STRIDER_TESTS=OFF: their program has no hook.
if(STRIDER_TESTS)
  target_compile_definitions(strider PRIVATE STRIDER_TEST_HOOKS)
endif()
