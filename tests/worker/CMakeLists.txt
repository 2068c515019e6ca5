# worker/'s unit tests: the A3C learner alone (and beside the server's rules
# in one process, bench/local_a3c.h), the ES episode's stall cut.
strider_add_test(a3c_learner_test LIBS strider_bench)
strider_add_test(stall_test LIBS strider_worker strider_run)
