# The mission end to end in the simulation (SimCell), in virtual time: the default scene (about
# 23 s simulated) and, with --cases 31, 30 randomised trials more (about 3 s of CPU each, so
# about 100 s on one core), whose success rate is bounded: at most one of the ~27 with the object
# may fail (see the test). A soak passes a larger --cases.
if(TARGET labmm_firmware AND TARGET labmm_sim)
  labmm_add_test(NAME mission_sim_test SOURCES mission_sim_test.cpp LABELS integration
                 LIBS labmm_firmware ARGS --cases 31 TIMEOUT 600)
endif()
# The device and mission tasks allocate nothing after init (counting allocator, 7 s simulated).
if(TARGET labmm_firmware AND TARGET labmm_sim)
  labmm_add_test(NAME mission_no_alloc_test SOURCES mission_no_alloc_test.cpp LABELS integration
                 LIBS labmm_firmware labmm_test_counting_allocator TIMEOUT 300)
endif()
# The command line: a bad scenario exits 2 naming the key; --json prints one document with the
# run hash (1 s simulated). The product binary is not built in the sanitizer trees.
if(TARGET labmm AND NOT LABMM_SANITIZE)
  add_test(NAME mission_sim_cli_bad_scenario COMMAND sh -c
    "out=$($<TARGET_FILE:labmm> sim --scenario ${CMAKE_CURRENT_SOURCE_DIR}/bad_scenario.yaml 2>&1); code=$?; echo \"$out\"; [ $code -eq 2 ] && echo \"$out\" | grep -q 'scenario.objekt: unknown key'")
  set_tests_properties(mission_sim_cli_bad_scenario PROPERTIES LABELS integration TIMEOUT 60)
  add_test(NAME mission_sim_cli_json COMMAND ${LABMM_EXPECT_OUTPUT} 0
    "\"hash\":\"[0-9a-f]{16}\",\"held_s\"" $<TARGET_FILE:labmm> sim --duration 1 --json)
  set_tests_properties(mission_sim_cli_json PROPERTIES LABELS integration TIMEOUT 120)
endif()
# Base and arm faults reach the mission: bus-off, a silent drive, the e-stop, a program stop
# (about 2 s simulated each), and the per-task statistics in the trial's JSON.
if(TARGET labmm_firmware AND TARGET labmm_sim)
  labmm_add_test(NAME mission_fault_test SOURCES mission_fault_test.cpp LABELS integration
                 LIBS labmm_firmware TIMEOUT 300)
endif()
