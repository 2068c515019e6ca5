# app/'s unit tests: errors' kinds to exit codes, the printed next steps.
strider_add_test(status_kinds_test LIBS strider_app)
strider_add_test(next_steps_test LIBS strider_app)
