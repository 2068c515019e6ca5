# run/'s unit tests: the TOML config files, checkpoints' checksums, event
# files, the health file, every writer under an armed write fault, and the
# settings tables against the wire messages and the committed files.
foreach(name config_file_test a3c_config_test network_keys_test tensorboard_test health_file_test
             write_faults_test config_settings_test)
  strider_add_test(${name} LIBS strider_run)
endforeach()
strider_add_test(checkpoint_file_test LIBS strider_coordinator)
