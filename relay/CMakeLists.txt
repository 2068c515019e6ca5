# strider_relay: `strider relay`, many workers over one connection to the
# coordinator's relay endpoint. Its workers' side is the coordinator's own
# ServerSocket (bind rule, CURVE, descriptor limit, counters).
add_library(strider_relay relay.cc)
target_include_directories(strider_relay PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(strider_relay PUBLIC strider_coordinator strider_proto spdlog::spdlog)
