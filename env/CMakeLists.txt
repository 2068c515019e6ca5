# strider_env: the walker on Box2D 2.3 (strider_box2d, env/box2d.cmake). Knows
# nothing of sockets, protobuf, threads or training.
add_library(strider_env
  bodies.cc
  contact_detector.cc
  course.cc
  episode.cc
  heuristic.cc
  lidar.cc
  observation.cc
  rng.cc
  scripted_policy.cc
  terrain.cc
  walker.cc
)
target_include_directories(strider_env PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(strider_env PUBLIC strider_box2d strider_base)
