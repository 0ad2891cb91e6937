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
