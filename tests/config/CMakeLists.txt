# config/'s unit tests: size limits checked up front, the terrain curriculum
# (on the wire, in the ES worker and the A3C learner).
strider_add_test(size_limits_test LIBS strider_coordinator)
strider_add_test(curriculum_test LIBS strider_app strider_worker strider_coordinator)
