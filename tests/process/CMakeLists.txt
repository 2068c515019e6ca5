# The suites that run the real `strider` program: real processes, real
# ZeroMQ sockets, real files, workers killed and runs resumed. strider is
# built before each of them (strider_add_test, tests/CMakeLists.txt).

# ES clusters: one and many workers bit-identical, killed and joining
# workers, a stopped and resumed coordinator; LSTM and mixture policies
# through the tools; robust fitness; hostile and lying peers; BYE.
strider_add_test(es_cluster_test LIBS strider_coordinator nlohmann_json::nlohmann_json)
strider_add_test(es_lstm_test LIBS strider_coordinator)
strider_add_test(es_from_a3c_test LIBS strider_coordinator)
strider_add_test(es_mixture_test LIBS strider_coordinator)
strider_add_test(robust_fitness_process_test LIBS strider_run)
strider_add_test(es_hostile_test LIBS strider_coordinator strider_worker)
strider_add_test(es_rogue_peers_test LIBS strider_coordinator strider_worker)
strider_add_test(es_worker_reregister_test LIBS strider_coordinator)
strider_add_test(farewell_test LIBS strider_coordinator strider_worker)
# Relays: workers behind `strider relay` processes, a relay killed and
# restarted, CURVE on both its sides, a forged relayed identity.
strider_add_test(relay_test
                 LIBS strider_coordinator strider_worker nlohmann_json::nlohmann_json)
# A3C: the parameter server and learners, convolutional policies, rogue learners.
strider_add_test(a3c_cluster_test LIBS strider_coordinator)
strider_add_test(conv_policy_test LIBS strider_coordinator)
strider_add_test(a3c_rogue_test LIBS strider_coordinator)
# `strider bench load` in small: a coordinator process and 20 simulated workers.
strider_add_test(load_bench_test LIBS strider_bench)
# --max-peers: a coordinator process refusing a third worker beyond 2.
strider_add_test(max_peers_test LIBS nlohmann_json::nlohmann_json)
# Liveness: killed workers and coordinators noticed; the health file's probe.
strider_add_test(liveness_test LIBS strider_coordinator nlohmann_json::nlohmann_json)
strider_add_test(health_probe_test)
# CURVE key files and encrypted runs; /metrics scraped from live runs.
strider_add_test(curve_test LIBS strider_coordinator nlohmann_json::nlohmann_json)
strider_add_test(prometheus_test LIBS strider_metrics nlohmann_json::nlohmann_json)
# Network namespaces (needs root and iproute2; reported SKIPPED where it cannot run).
strider_add_test(netns_test LIBS strider_coordinator nlohmann_json::nlohmann_json)
# Failed writes: a full disk, a read-only checkpoints folder, a metrics file
# that cannot be written, through the test hook STRIDER_TEST_WRITE_FAULT
# (run/write_faults.h) and through real mounts (root; SKIPPED without).
strider_add_test(write_failure_test LIBS strider_run)
# Damaged checkpoints against every reader, and `strider seal`.
strider_add_test(checkpoint_damage_test LIBS strider_run)
strider_add_test(seal_test LIBS strider_run)
# The program's exit codes, size limits and TensorBoard files of real runs.
strider_add_test(status_kinds_process_test)
strider_add_test(size_limits_process_test)
strider_add_test(tensorboard_process_test LIBS strider_run)
# The tools on runs and checkpoints: determinism across processes, parity,
# evaluate, select, inspect, plot, compare, trained policies, what train prints last.
strider_add_test(determinism_process_test)
strider_add_test(parity_program_test)
strider_add_test(evaluate_test
                 LIBS strider_app strider_worker strider_coordinator nlohmann_json::nlohmann_json)
strider_add_test(select_test LIBS strider_common nlohmann_json::nlohmann_json)
strider_add_test(inspect_test)
strider_add_test(plot_test)
strider_add_test(compare_test LIBS strider_run)
strider_add_test(trained_policy_test)
strider_add_test(next_steps_process_test)

# README command 1: scripts/quickstart.sh's phases in short, on this build;
# and the packages it installs bring every file the strider target is built
# from (dpkg; skipped (77) where there is none).
add_test(NAME Quickstart.EveryPhaseRunsAndIsTimed WORKING_DIRECTORY ${PROJECT_BINARY_DIR}/tests
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/process/quickstart_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR})
add_test(NAME Quickstart.StriderPackagesBringTheStriderBuild
         WORKING_DIRECTORY ${PROJECT_BINARY_DIR}/tests
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/process/strider_packages_test.sh
                 ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(Quickstart.StriderPackagesBringTheStriderBuild PROPERTIES
                     SKIP_RETURN_CODE 77)

