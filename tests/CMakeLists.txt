# The tests, by layer (docs/architecture.md, "Tests"): a folder per layer of
# unit tests, named as the source folder whose code they test (env/, common/,
# config/, proto/, run/, coordinator/, worker/, parity/, render/, app/);
# process/ for the suites that run the real `strider` program (real
# processes, real sockets, real files); support/ the helpers they share. Each
# folder's CMakeLists.txt lists its tests with strider_add_test. Here: that
# function, the scripts' tests (containers, Slurm, Kubernetes) and the checks
# of the whole tree (layers, links, flags, format).
include(GoogleTest)

# Tests read the reference's golden files from ../shared (beside the clone, as
# in CI); override with -DSTRIDER_SHARED_DIR=... The programs never need it.
set(STRIDER_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The shared/ folder")

# strider_add_test(NAME [SOURCES file.cc ...] [LIBS target ...])
#
# A GoogleTest executable NAME from SOURCES (default NAME.cc), linked with
# LIBS beside what every test links, each of its tests a CTest entry named
# Suite.Test, labelled `process` in process/, else `unit-FOLDER` (one label:
# gtest_discover_tests splits a list; `ctest -L unit` runs every unit test,
# `ctest -L unit-run` run/'s). Every test sees STRIDER_BINARY (the strider
# program), STRIDER_SOURCE_DIR and STRIDER_SHARED_DIR; a test in
# process/ runs the program, so the program is built before it. They run
# from the build's tests/ folder. GoogleTest's "[  SKIPPED ]" is reported as
# skipped, not passed.
function(strider_add_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;LIBS")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "strider_add_test(${name}): unknown arguments ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT arg_SOURCES)
    set(arg_SOURCES ${name}.cc)
  endif()
  get_filename_component(folder ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  add_executable(${name} ${arg_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE strider_env strider_parity strider_child_process
                        GTest::gtest_main ${arg_LIBS})
  target_compile_definitions(${name} PRIVATE
    STRIDER_SHARED_DIR="${STRIDER_SHARED_DIR}"
    STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STRIDER_BINARY="$<TARGET_FILE:strider>")
  # The tests' own code is glue around the libraries, which keep -O3: -O1
  # compiles it a quarter faster.
  target_compile_options(${name} PRIVATE -O1)
  if(folder STREQUAL "process")
    add_dependencies(${name} strider)
    set(label process)
  else()
    set(label unit-${folder})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       WORKING_DIRECTORY ${PROJECT_BINARY_DIR}/tests
                       PROPERTIES LABELS ${label})
endfunction()

foreach(folder env common config proto run coordinator worker parity render app process)
  add_subdirectory(${folder})
endforeach()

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

# Box2D 2.3's objects hold no FMA/AVX instruction, even when the user's
# flags ask for them (env/box2d.cmake): the reference's bits.
add_test(NAME Box2D.FlagsKeepTheReferencesBits
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/box2d_flags_test.sh ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR})
set_tests_properties(Box2D.FlagsKeepTheReferencesBits PROPERTIES TIMEOUT 300)
# Every #include points down the layers (docs/architecture.md).
add_test(NAME IncludeLayers.EveryIncludePointsDown
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/include_layers_test.sh ${PROJECT_SOURCE_DIR})
# The documentation: every relative link of README.md and docs/ resolves (file
# and heading); docs/usage.md's flags are the binary's --help.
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
