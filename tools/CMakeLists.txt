# strider_parity: reads the reference's golden files and checks the
# environment against them (`strider parity`, tests/parity_test.cc).
add_library(strider_parity parity.cc)
target_include_directories(strider_parity PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(strider_parity PUBLIC strider_env nlohmann_json::nlohmann_json)
