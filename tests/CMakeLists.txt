include(GoogleTest)

# Tests read the reference's golden files from ../shared (beside the clone, as
# in CI); override with -DSTRIDER_SHARED_DIR=... The programs never need it.
set(STRIDER_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The shared/ folder")

function(strider_test name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE strider_env strider_parity strider_child_process
                        GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    STRIDER_SHARED_DIR="${STRIDER_SHARED_DIR}"
    STRIDER_BINARY="$<TARGET_FILE:strider>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  # The tests' own code is glue around the libraries, which keep -O3: -O1
  # compiles it a quarter faster.
  target_compile_options(${name} PRIVATE -O1)
endfunction()

strider_test(rng_test rng_test.cc)
strider_test(terrain_test terrain_test.cc)
strider_test(course_test course_test.cc)
strider_test(walker_test walker_test.cc)
strider_test(determinism_test determinism_test.cc)
add_dependencies(determinism_test strider)
strider_test(episode_stats_test episode_stats_test.cc)
strider_test(allocation_test allocation_test.cc)

# common/: the training maths.
strider_test(detmath_test detmath_test.cc)
target_link_libraries(detmath_test PRIVATE strider_common)
strider_test(noise_test noise_test.cc)
target_link_libraries(noise_test PRIVATE strider_common)
strider_test(philox_lanes_test philox_lanes_test.cc)
target_link_libraries(philox_lanes_test PRIVATE strider_common)
strider_test(mlp_test mlp_test.cc)
target_link_libraries(mlp_test PRIVATE strider_common)
strider_test(lstm_policy_test lstm_policy_test.cc)
target_link_libraries(lstm_policy_test PRIVATE strider_common)
strider_test(conv_stack_test conv_stack_test.cc)
target_link_libraries(conv_stack_test PRIVATE strider_common)
strider_test(conv_net_test conv_net_test.cc)
target_link_libraries(conv_net_test PRIVATE strider_common)
strider_test(obs_history_test obs_history_test.cc)
target_link_libraries(obs_history_test PRIVATE strider_common)
strider_test(policy_runner_test policy_runner_test.cc)
target_link_libraries(policy_runner_test PRIVATE strider_coordinator strider_worker)
target_compile_definitions(policy_runner_test PRIVATE STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
strider_test(mixture_policy_test mixture_policy_test.cc)
target_link_libraries(mixture_policy_test PRIVATE strider_app)
target_compile_definitions(mixture_policy_test PRIVATE STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
strider_test(ranks_test ranks_test.cc)
target_link_libraries(ranks_test PRIVATE strider_common)
strider_test(adam_test adam_test.cc)
target_link_libraries(adam_test PRIVATE strider_common)
strider_test(normalizer_test normalizer_test.cc)
target_link_libraries(normalizer_test PRIVATE strider_common)
strider_test(obs_transform_test obs_transform_test.cc)
target_link_libraries(obs_transform_test PRIVATE strider_common)
strider_test(es_test es_test.cc)
target_link_libraries(es_test PRIVATE strider_common)
strider_test(parity_test parity_test.cc)
strider_test(unit_scheduler_test unit_scheduler_test.cc)
target_link_libraries(unit_scheduler_test PRIVATE strider_coordinator)
strider_test(unit_scheduler_index_test unit_scheduler_index_test.cc)
target_link_libraries(unit_scheduler_index_test PRIVATE strider_coordinator)
strider_test(verified_units_test verified_units_test.cc)
target_link_libraries(verified_units_test PRIVATE strider_coordinator)
strider_test(peer_standing_test peer_standing_test.cc)
target_link_libraries(peer_standing_test PRIVATE strider_coordinator)
strider_test(peer_table_test peer_table_test.cc)
target_link_libraries(peer_table_test PRIVATE strider_coordinator)
strider_test(run_reporter_test run_reporter_test.cc)
target_link_libraries(run_reporter_test PRIVATE strider_coordinator)
strider_test(run_failure_test run_failure_test.cc)
target_link_libraries(run_failure_test PRIVATE strider_coordinator)
strider_test(es_run_record_test es_run_record_test.cc)
target_link_libraries(es_run_record_test PRIVATE strider_coordinator)
strider_test(es_dispatch_test es_dispatch_test.cc)
target_link_libraries(es_dispatch_test PRIVATE strider_coordinator)
strider_test(es_cluster_test es_cluster_test.cc)
target_link_libraries(es_cluster_test PRIVATE strider_coordinator nlohmann_json::nlohmann_json)
add_dependencies(es_cluster_test strider)
# ES with an LSTM policy through the binary: determinism, resume, the tools.
strider_test(es_mixture_test es_mixture_test.cc)
target_link_libraries(es_mixture_test PRIVATE strider_coordinator)
target_compile_definitions(es_mixture_test PRIVATE STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(es_mixture_test strider)
strider_test(es_lstm_test es_lstm_test.cc)
target_link_libraries(es_lstm_test PRIVATE strider_coordinator)
target_compile_definitions(es_lstm_test PRIVATE STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(es_lstm_test strider)
strider_test(es_hostile_test es_hostile_test.cc)
target_link_libraries(es_hostile_test PRIVATE strider_coordinator strider_worker)
add_dependencies(es_hostile_test strider)
strider_test(es_rogue_peers_test es_rogue_peers_test.cc)
target_link_libraries(es_rogue_peers_test PRIVATE strider_coordinator strider_worker)
add_dependencies(es_rogue_peers_test strider)
# Relays: workers behind `strider relay` processes, a relay killed and
# restarted, CURVE on both its sides, a forged relayed identity.
strider_test(relay_test relay_test.cc)
target_link_libraries(relay_test PRIVATE strider_coordinator strider_worker nlohmann_json::nlohmann_json)
target_compile_definitions(relay_test PRIVATE STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(relay_test strider)
# The end of a run: BYE answered with BYE, a missed BYE told again.
strider_test(farewell_test farewell_test.cc)
target_link_libraries(farewell_test PRIVATE strider_coordinator strider_worker)
add_dependencies(farewell_test strider)
strider_test(es_worker_reregister_test es_worker_reregister_test.cc)
target_link_libraries(es_worker_reregister_test PRIVATE strider_coordinator)
add_dependencies(es_worker_reregister_test strider)
# `strider bench load` in small: a coordinator process and 20 simulated workers.
strider_test(load_bench_test load_bench_test.cc)
target_link_libraries(load_bench_test PRIVATE strider_bench)
add_dependencies(load_bench_test strider)
# --max-peers: a coordinator process refusing a third worker beyond 2.
strider_test(max_peers_test max_peers_test.cc)
target_link_libraries(max_peers_test PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(max_peers_test strider)
# The liveness probe's health file and `strider health`, against stopped processes.
strider_test(status_kinds_test status_kinds_test.cc)
target_link_libraries(status_kinds_test PRIVATE strider_app)
add_dependencies(status_kinds_test strider)
strider_test(health_file_test health_file_test.cc)
target_link_libraries(health_file_test PRIVATE strider_run)
add_dependencies(health_file_test strider)
strider_test(transport_test transport_test.cc)
target_link_libraries(transport_test PRIVATE strider_proto)
strider_test(curve_test curve_test.cc)
target_link_libraries(curve_test PRIVATE strider_coordinator nlohmann_json::nlohmann_json)
add_dependencies(curve_test strider)
strider_test(liveness_test liveness_test.cc)
target_link_libraries(liveness_test PRIVATE strider_coordinator nlohmann_json::nlohmann_json)
target_compile_definitions(liveness_test PRIVATE STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(liveness_test strider)
# Needs root and iproute2; reported SKIPPED (not passed) where it cannot run.
add_executable(netns_test netns_test.cc)
target_include_directories(netns_test PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(netns_test PRIVATE strider_coordinator strider_child_process nlohmann_json::nlohmann_json
                      GTest::gtest_main)
target_compile_definitions(netns_test PRIVATE STRIDER_BINARY="$<TARGET_FILE:strider>"
                           STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(netns_test strider)
gtest_discover_tests(netns_test DISCOVERY_TIMEOUT 60
                     PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
# Disk full and read-only folders in a mount namespace of its own: needs root
# for those, reported SKIPPED (not passed) without it.
add_executable(write_failure_test write_failure_test.cc)
target_include_directories(write_failure_test PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(write_failure_test PRIVATE strider_run strider_child_process GTest::gtest_main)
target_compile_definitions(write_failure_test PRIVATE STRIDER_BINARY="$<TARGET_FILE:strider>")
target_compile_options(write_failure_test PRIVATE -O1)
add_dependencies(write_failure_test strider)
gtest_discover_tests(write_failure_test DISCOVERY_TIMEOUT 60
                     PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
strider_test(trained_policy_test trained_policy_test.cc)
target_compile_definitions(trained_policy_test PRIVATE STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(trained_policy_test strider)
# `strider evaluate` through the binary, and the outcomes and table under it.
strider_test(evaluate_test evaluate_test.cc)
target_link_libraries(evaluate_test PRIVATE strider_app)
target_link_libraries(evaluate_test PRIVATE strider_worker strider_coordinator
                      nlohmann_json::nlohmann_json)
target_compile_definitions(evaluate_test PRIVATE STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(evaluate_test strider)
strider_test(config_file_test config_file_test.cc)
target_link_libraries(config_file_test PRIVATE strider_run)
strider_test(a3c_config_test a3c_config_test.cc)
target_link_libraries(a3c_config_test PRIVATE strider_run)
strider_test(network_keys_test network_keys_test.cc)
target_link_libraries(network_keys_test PRIVATE strider_run)
target_compile_definitions(network_keys_test PRIVATE STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
strider_test(convert_test convert_test.cc)
target_link_libraries(convert_test PRIVATE strider_proto)
strider_test(config_settings_test config_settings_test.cc)
target_link_libraries(config_settings_test PRIVATE strider_run)
target_compile_definitions(config_settings_test PRIVATE STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
strider_test(curriculum_test curriculum_test.cc)
target_link_libraries(curriculum_test PRIVATE strider_app)
target_link_libraries(curriculum_test PRIVATE strider_worker strider_coordinator)
strider_test(actor_critic_test actor_critic_test.cc)
target_link_libraries(actor_critic_test PRIVATE strider_common)
strider_test(recurrent_actor_critic_test recurrent_actor_critic_test.cc)
target_link_libraries(recurrent_actor_critic_test PRIVATE strider_common)
strider_test(mixture_actor_critic_test mixture_actor_critic_test.cc)
target_link_libraries(mixture_actor_critic_test PRIVATE strider_checkpoint_policy)
target_compile_definitions(mixture_actor_critic_test PRIVATE STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
strider_test(advantages_test advantages_test.cc)
target_link_libraries(advantages_test PRIVATE strider_common)
strider_test(param_server_test param_server_test.cc)
target_link_libraries(param_server_test PRIVATE strider_coordinator)
strider_test(a3c_admission_test a3c_admission_test.cc)
target_link_libraries(a3c_admission_test PRIVATE strider_coordinator)
strider_test(a3c_run_record_test a3c_run_record_test.cc)
target_link_libraries(a3c_run_record_test PRIVATE strider_coordinator)
target_compile_definitions(a3c_run_record_test PRIVATE STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
strider_test(a3c_report_test a3c_report_test.cc)
target_link_libraries(a3c_report_test PRIVATE strider_coordinator)
strider_test(a3c_learner_test a3c_learner_test.cc)
target_link_libraries(a3c_learner_test PRIVATE strider_bench)
strider_test(a3c_cluster_test a3c_cluster_test.cc)
target_link_libraries(a3c_cluster_test PRIVATE strider_coordinator)
target_compile_definitions(a3c_cluster_test PRIVATE STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(a3c_cluster_test strider)
strider_test(conv_policy_test conv_policy_test.cc)
target_link_libraries(conv_policy_test PRIVATE strider_coordinator)
add_dependencies(conv_policy_test strider)
strider_test(a3c_rogue_test a3c_rogue_test.cc)
target_link_libraries(a3c_rogue_test PRIVATE strider_coordinator)
add_dependencies(a3c_rogue_test strider)
strider_test(es_state_test es_state_test.cc)
target_link_libraries(es_state_test PRIVATE strider_coordinator)
strider_test(checkpoint_file_test checkpoint_file_test.cc)
target_link_libraries(checkpoint_file_test PRIVATE strider_coordinator)
strider_test(size_limits_test size_limits_test.cc)
target_link_libraries(size_limits_test PRIVATE strider_coordinator)
add_dependencies(size_limits_test strider)
strider_test(checkpoint_damage_test checkpoint_damage_test.cc)
target_link_libraries(checkpoint_damage_test PRIVATE strider_run)
add_dependencies(checkpoint_damage_test strider)
strider_test(tensorboard_test tensorboard_test.cc)
target_link_libraries(tensorboard_test PRIVATE strider_run)
add_dependencies(tensorboard_test strider)
# render/ and `strider plot`.
strider_test(render_test render_test.cc)
target_link_libraries(render_test PRIVATE strider_render)
strider_test(plot_test plot_test.cc)
add_dependencies(plot_test strider)
strider_test(inspect_test inspect_test.cc)
add_dependencies(inspect_test strider)
target_compile_definitions(inspect_test PRIVATE STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# What `strider train` prints at the end, through the binary and alone.
strider_test(next_steps_test next_steps_test.cc)
target_link_libraries(next_steps_test PRIVATE strider_app)
add_dependencies(next_steps_test strider)
strider_test(compare_test compare_test.cc)
add_dependencies(compare_test strider)
target_compile_definitions(compare_test PRIVATE STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Real containers (tests/container/): the image through docker-compose.yml on
# podman, a coordinator and 3 -> 5 workers with one killed, bit-identical to a
# local run. Needs root and the container packages; skipped (77) otherwise.
# The first run on a machine also makes the base image (debootstrap, minutes).
add_test(NAME ContainerTest.ComposeClusterMatchesLocalRun
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/container/compose_cluster_test.sh
                 $<TARGET_FILE:strider>)
# COST: the longest test starts first, so that the others fill the other core
# meanwhile (a fresh clone has no timings for CTest to order by).
set_tests_properties(ContainerTest.ComposeClusterMatchesLocalRun PROPERTIES
                     LABELS container TIMEOUT 1800 SKIP_RETURN_CODE 77 COST 1000)

# Slurm (deploy/slurm/): the batch script on a real cluster of the test's own
# (munge, slurmctld, two slurmd on this host), the worker step killed and the
# job requeued mid-run, bit-identical to `strider train`. Needs root and the
# Slurm packages; skipped (77) otherwise.
add_test(NAME SlurmTest.BatchJobMatchesLocalRun
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/slurm/slurm_job_test.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:strider>)
set_tests_properties(SlurmTest.BatchJobMatchesLocalRun PROPERTIES
                     LABELS slurm TIMEOUT 300 SKIP_RETURN_CODE 77)

# README command 1: scripts/quickstart.sh's phases in short, on this build;
# and the packages it installs bring every file the strider target is built
# from (dpkg; skipped (77) where there is none).
add_test(NAME Quickstart.EveryPhaseRunsAndIsTimed
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/quickstart_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR})
add_test(NAME Quickstart.StriderPackagesBringTheStriderBuild
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/strider_packages_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR})
set_tests_properties(Quickstart.StriderPackagesBringTheStriderBuild PROPERTIES
                     SKIP_RETURN_CODE 77)

# The documentation: every relative link of README.md and docs/ resolves (file
# and heading); docs/usage.md's flags are the binary's --help.
# Box2D 2.3's objects hold no FMA/AVX instruction, even when the user's
# flags ask for them (env/box2d.cmake): the reference's bits.
add_test(NAME Box2D.FlagsKeepTheReferencesBits
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/box2d_flags_test.sh ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR})
set_tests_properties(Box2D.FlagsKeepTheReferencesBits PROPERTIES TIMEOUT 300)
add_test(NAME IncludeLayers.EveryIncludePointsDown
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/include_layers_test.sh ${PROJECT_SOURCE_DIR})
add_test(NAME Docs.RelativeLinksResolve
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/doc_links_test.sh ${PROJECT_SOURCE_DIR})
add_test(NAME Docs.UsageListsEveryFlag
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/flags-doc.sh $<TARGET_FILE:strider> --check)

# The tree follows .clang-format (skipped where clang-format is not installed).
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  add_test(NAME FormatCheck.TreeFollowsClangFormat
           COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${CLANG_FORMAT} -DROOT=${PROJECT_SOURCE_DIR}
                   -P ${PROJECT_SOURCE_DIR}/tests/format_check.cmake)
endif()
# EsConfig::stall_steps: the cut of a standing walker's training episode.
# episodes_per_candidate: seeds, units, ranks over means, the worker, real runs.
strider_test(robust_fitness_test robust_fitness_test.cc)
target_link_libraries(robust_fitness_test PRIVATE strider_coordinator strider_worker strider_run)
add_dependencies(robust_fitness_test strider)
strider_test(stall_test stall_test.cc)
target_link_libraries(stall_test PRIVATE strider_worker strider_run)
target_compile_definitions(stall_test PRIVATE STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# strider seal: checksums for checkpoints written before them.
strider_test(seal_test seal_test.cc)
target_link_libraries(seal_test PRIVATE strider_run)
add_dependencies(seal_test strider)
target_compile_definitions(seal_test PRIVATE STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Kubernetes (deploy/k8s/), without a cluster: every kustomization rendered
# with `kubectl kustomize`, each object checked against the API schema
# (kubernetes-models from npm, installed into the build tree on the first run)
# and the whole against docker-compose.yml; skipped (77) without kubectl, node
# or npm. And the manifests' entry point with the real strider: exit codes,
# SIGTERM -> 143, the same command resumes, bit-identical to `strider train`.
add_test(NAME K8s.ManifestsValidAndAgreeWithCompose
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/k8s/manifests_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/k8s-test)
set_tests_properties(K8s.ManifestsValidAndAgreeWithCompose PROPERTIES
                     LABELS k8s SKIP_RETURN_CODE 77 TIMEOUT 600)
add_test(NAME K8s.EntryPointStopsResumesAndMatchesTrain
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/k8s/entry_test.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:strider>)
set_tests_properties(K8s.EntryPointStopsResumesAndMatchesTrain PROPERTIES LABELS k8s TIMEOUT 600)

# /metrics scraped from live runs (metrics/, deploy/grafana/).
strider_test(prometheus_test prometheus_test.cc)
target_link_libraries(prometheus_test PRIVATE strider_metrics nlohmann_json::nlohmann_json)
target_compile_definitions(prometheus_test PRIVATE STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
