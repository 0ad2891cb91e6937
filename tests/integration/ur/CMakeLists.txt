labmm_add_test(NAME ur_driver_emulator_test SOURCES driver_emulator_test.cpp
  LABELS integration LIBS labmm_ur labmm_sim_ur_emulator SANITIZE)
# An independent client (Python, stdlib only) against the standalone `labmm ur-emulator` on
# real TCP ports (offset 1700 so it runs beside other tests).
# Registered whatever is installed (python3 is a test package), so every tree has the same tests.
if(TARGET labmm AND NOT LABMM_SANITIZE)
  add_test(NAME ur_python_rtde_client
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/rtde_python_client.py $<TARGET_FILE:labmm> 1700)
  set_tests_properties(ur_python_rtde_client PROPERTIES LABELS integration TIMEOUT 60)
endif()
labmm_add_test(NAME ur_tcp_rearm_test SOURCES tcp_rearm_test.cpp LABELS integration
  LIBS labmm_ur labmm_sim_ur_emulator labmm_linux Threads::Threads TIMEOUT 60)
if(TARGET ur_tcp_rearm_test)
  target_include_directories(ur_tcp_rearm_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/timing/ur)
endif()
# The emulator's robot ports on loopback TCP against several, idle, reconnecting and flooding
# clients (offsets 1900-1950: every port below the ephemeral range).
labmm_add_test(NAME ur_emulator_clients_test SOURCES emulator_clients_test.cpp LABELS integration
  LIBS labmm_ur labmm_sim_ur_emulator labmm_linux Threads::Threads TIMEOUT 120)
labmm_add_test(NAME ur_pc_server_test SOURCES pc_server_test.cpp LABELS integration
  LIBS labmm_ur labmm_linux TIMEOUT 60)
# `labmm ur-emulator`'s --host and --port-offset (offsets 1960-1962 and the top of the range).
if(TARGET labmm AND NOT LABMM_SANITIZE)
  labmm_add_test(NAME ur_emulator_cli_test SOURCES ur_emulator_cli_test.cpp LABELS integration
    TIMEOUT 60 LIBS labmm_test_process)
  if(TARGET ur_emulator_cli_test)
    add_dependencies(ur_emulator_cli_test labmm)
    set_tests_properties(ur_emulator_cli_test PROPERTIES ENVIRONMENT "LABMM_BIN=$<TARGET_FILE:labmm>")
  endif()
endif()
