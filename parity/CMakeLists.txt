# strider_parity: reads the reference's golden files and checks the
# environment against them (`strider parity`; tests/parity/parity_test.cc).
add_library(strider_parity
  golden_json.cc
  parity.cc
  parity_box2d.cc
  parity_episode.cc
  parity_format.cc
  parity_trajectory.cc
  parity_report.cc
  parity_rng.cc
  parity_terrain.cc
)
target_include_directories(strider_parity PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(strider_parity PUBLIC strider_env nlohmann_json::nlohmann_json)
