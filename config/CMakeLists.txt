# strider_config: a run's configuration, above both the environment (env/,
# whose terrain options it names) and the maths (common/, whose policy spec an
# ES config is): every key of an ES and an A3C run with its default, range
# and meaning, their validation, the training terrain they imply, and every
# size limit on what strider sends and stores. Parsed at the edge (run/, app/)
# and passed down.
add_library(strider_config size_limits.cc es_config.cc a3c_config.cc es_settings.cc a3c_settings.cc)
target_include_directories(strider_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(strider_config PUBLIC strider_common strider_env)
