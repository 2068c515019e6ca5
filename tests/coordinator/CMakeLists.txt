# coordinator/'s unit tests, without sockets: scheduling, dispatch, verified
# units, peers' standing, the run's records and reports, the A3C push rules,
# robust fitness's units and ranks.
foreach(name unit_scheduler_test unit_scheduler_index_test verified_units_test peer_standing_test
             peer_table_test run_reporter_test run_failure_test es_run_record_test es_dispatch_test
             param_server_test a3c_admission_test a3c_run_record_test a3c_report_test es_state_test)
  strider_add_test(${name} LIBS strider_coordinator)
endforeach()
strider_add_test(robust_fitness_test LIBS strider_coordinator strider_worker strider_run)
