# strider_common: the transport-free training maths (ES noise, the policy
# networks and their runner, ranks, Adam, observation statistics). Random123
# is header-only from /usr/include (librandom123-dev), so it needs no target.
# The maths take the observation and action sizes from env/observation.h, a
# header of constants; they link nothing of env/ (and so not Box2D). A run's
# configuration is the layer above (config/).
add_library(strider_common
  actor_critic.cc
  adam.cc
  advantages.cc
  conv_net.cc
  conv_stack.cc
  dense_net.cc
  detmath.cc
  es.cc
  gate_fit.cc
  lstm_cell.cc
  lstm_policy.cc
  mixture_mean.cc
  mixture_policy.cc
  mlp.cc
  noise.cc
  philox_lanes.cc
  normalizer.cc
  obs_history.cc
  obs_transform.cc
  policy_network.cc
  policy_runner.cc
  ranks.cc
  rmsprop.cc
)
target_include_directories(strider_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(strider_common PUBLIC Eigen3::Eigen strider_base)
