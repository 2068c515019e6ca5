# strider_coordinator: the ES coordinator (scheduling, leases, updates) and
# the A3C parameter server (its rules, its loop); the run folder they write is
# strider_run's (run/).
add_library(strider_coordinator
  a3c_admission.cc
  es_state.cc
  param_server.cc
  peer_standing.cc
  peer_table.cc
  run_reporter.cc
  unit_scheduler.cc
  verified_units.cc
)
# The server loops; the fuzz build (STRIDER_FUZZ) tests the decoders and the
# rules above and does not compile them.
if(NOT STRIDER_FUZZ)
  target_sources(strider_coordinator PRIVATE a3c_evaluations.cc a3c_report.cc a3c_run_record.cc
                                             a3c_server.cc es_coordinator.cc es_dispatch.cc
                                             es_report.cc es_run_record.cc es_verifier.cc
                                             farewell.cc peer_server.cc run_failure.cc
                                             run_start.cc server_socket.cc)
endif()
target_include_directories(strider_coordinator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(strider_coordinator PUBLIC strider_config strider_proto strider_run
                      strider_metrics spdlog::spdlog nlohmann_json::nlohmann_json)
