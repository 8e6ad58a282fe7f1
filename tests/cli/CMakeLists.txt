# End-to-end tests of the `icedem` executable as a user runs it.
add_test(NAME cli.serve_health_and_sigterm
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/serve_sigterm_test.sh" $<TARGET_FILE:icedem>)
add_test(NAME cli.help_and_version
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/help_version_test.sh" $<TARGET_FILE:icedem>)
set_tests_properties(cli.serve_health_and_sigterm cli.help_and_version PROPERTIES TIMEOUT 60)
add_test(NAME cli.run_and_presets
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh" $<TARGET_FILE:icedem>)
set_tests_properties(cli.run_and_presets PROPERTIES TIMEOUT 120)
