# `labmm run` against the standalone `labmm ur-emulator` on loopback (ports + 2650), a recorded
# RGB-D sequence rendered by the test, and the simulated base and gripper. Real time (about 30 s
# when it completes), two executive threads beside the emulator's: labelled timing too, and run
# serially, since a machine loaded by other work stalls the wall-clock loops (docs/campaign.md).
if(TARGET labmm AND NOT LABMM_SANITIZE)
  labmm_add_test(NAME run_emulator_test SOURCES run_emulator_test.cpp LABELS integration timing
    TIMEOUT 180 SERIAL LIBS labmm_firmware nlohmann_json::nlohmann_json labmm_test_process)
  if(TARGET run_emulator_test)
    add_dependencies(run_emulator_test labmm)
    set_tests_properties(run_emulator_test PROPERTIES ENVIRONMENT "LABMM_BIN=$<TARGET_FILE:labmm>")
  endif()
endif()

# `labmm run` device bring-up: a refused, unresolvable or silent arm, a gripper or camera on
# /dev/null (beside a real `labmm ur-emulator`), each exit 1 naming the device before anything
# moved; all devices up, the run starts. About 10 s, real time.
if(TARGET labmm AND NOT LABMM_SANITIZE)
  labmm_add_test(NAME run_bring_up_test SOURCES run_bring_up_test.cpp LABELS integration
    TIMEOUT 120 LIBS labmm_firmware nlohmann_json::nlohmann_json labmm_test_process)
  if(TARGET run_bring_up_test)
    add_dependencies(run_bring_up_test labmm)
    set_tests_properties(run_bring_up_test PROPERTIES ENVIRONMENT "LABMM_BIN=$<TARGET_FILE:labmm>")
  endif()
endif()

# Bad configuration files at the command line (run, sim, campaign, detect): a table of argv and
# file content -> exit 2 and the key or file named. About 15 s (20 labmm starts of ~0.6 s on the
# loaded 2-core machine).
if(TARGET labmm)
  labmm_add_test(NAME config_cli_test SOURCES config_cli_test.cpp LABELS integration
    TIMEOUT 120 LIBS labmm_firmware nlohmann_json::nlohmann_json labmm_test_process ${OpenCV_LIBS})
  if(TARGET config_cli_test)
    add_dependencies(config_cli_test labmm)
    set_tests_properties(config_cli_test PROPERTIES ENVIRONMENT "LABMM_BIN=$<TARGET_FILE:labmm>")
  endif()
endif()
