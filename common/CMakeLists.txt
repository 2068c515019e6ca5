# strider_status: the error type that every layer returns instead of throwing.
# Header-only and dependency-free, so that env/ may use it without depending on
# the rest of common/.
add_library(strider_status INTERFACE)
target_include_directories(strider_status INTERFACE ${PROJECT_SOURCE_DIR})

# strider_common: the transport-free training maths (ES noise, policy network,
# ranks, Adam, observation statistics). Random123 is header-only from
# /usr/include (librandom123-dev), so it needs no target.
add_library(strider_common
  actor_critic.cc
  adam.cc
  advantages.cc
  detmath.cc
  es.cc
  mlp.cc
  noise.cc
  normalizer.cc
  ranks.cc
  rmsprop.cc
  size_limits.cc
)
target_include_directories(strider_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(strider_common PUBLIC Eigen3::Eigen strider_status)
