# env/'s unit tests: the RNG, terrain, courses, the walker, the reference's
# episodes and hashes, no allocation per step.
strider_add_test(rng_test)
strider_add_test(terrain_test)
strider_add_test(course_test)
strider_add_test(walker_test)
strider_add_test(determinism_test)
strider_add_test(episode_stats_test)
strider_add_test(allocation_test)
