# strider_metrics: Prometheus exposition (prometheus-cpp from Debian): the
# /metrics endpoint of a server or worker, the run report's scalars as
# samples, process memory.
add_library(strider_metrics
  exporter.cc
  listen_address.cc
  process_memory.cc
  push_histograms.cc
  report_collector.cc
  wire_counters.cc
  worker_counters.cc
)
target_include_directories(strider_metrics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(strider_metrics PUBLIC strider_common prometheus-cpp::core
                      prometheus-cpp::pull nlohmann_json::nlohmann_json spdlog::spdlog)
