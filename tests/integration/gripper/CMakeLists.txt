# The real driver on real libmodbus RTU code, against the simulated Hand-E on the master side of
# a pseudo-terminal. About 4 s in all (115200 baud over a pty is fast; the slowest case waits out
# three 250 ms response timeouts). Also under TSan: the I/O thread and the server thread.
labmm_add_test(NAME hande_pty_test SOURCES hande_pty_test.cpp
  LABELS integration LIBS labmm_gripper labmm_sim_hande labmm_linux TIMEOUT 120 SANITIZE)

# `labmm gripper --simulated` end to end: the JSON document and the exit codes (about 2.5 s: one
# simulated activation of 1.5 s).
if(TARGET labmm)
  labmm_add_test(NAME gripper_cli_test SOURCES gripper_cli_test.cpp LABELS integration TIMEOUT 120
    LIBS nlohmann_json::nlohmann_json)
  if(TARGET gripper_cli_test)
    add_dependencies(gripper_cli_test labmm)
    set_tests_properties(gripper_cli_test PROPERTIES ENVIRONMENT "LABMM_BIN=$<TARGET_FILE:labmm>")
  endif()
endif()
