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
