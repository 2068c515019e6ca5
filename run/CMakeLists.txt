# strider_run: the run folder, with no sockets: its layout, checkpoints
# (checksummed), metrics, TensorBoard event files (TFRecord framing, CRC32C
# from Intel's ISA-L), the TOML config files, CURVE key files, and the one
# atomic writer every file goes through, over the seam where a test fails
# writes (write_faults.h). Used by the servers (coordinator/), the programs
# (app/), the benchmarks, fuzz/ and tests/ alike; and the health file a
# liveness probe reads.
add_library(strider_run
  a3c_checkpoint.cc
  atomic_file.cc
  checkpoint_file.cc
  config_file.cc
  health_file.cc
  key_files.cc
  run_files.cc
  tensorboard_reader.cc
  tensorboard_writer.cc
  tfrecord.cc
  write_faults.cc
)
target_include_directories(strider_run PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(strider_run PUBLIC strider_config strider_proto nlohmann_json::nlohmann_json
                      PRIVATE PkgConfig::ISAL tomlplusplus::tomlplusplus spdlog::spdlog)
