# planners/grasp unit tests. The randomised ones take their case count from --cases (CI's counts
# below; a soak runs e.g. build/bin/grasp_selector_test --cases 2000).
labmm_add_test(NAME grasp_family_test SOURCES grasp_family_test.cpp LABELS unit SANITIZE
  LIBS labmm_grasp labmm_robot ARGS --cases 2000)
labmm_add_test(NAME grasp_scene_clearance_test SOURCES scene_clearance_test.cpp LABELS unit SANITIZE
  LIBS labmm_grasp labmm_collision labmm_robot ARGS --cases 150)
labmm_add_test(NAME grasp_selector_test SOURCES grasp_selector_test.cpp LABELS unit SANITIZE
  LIBS labmm_grasp labmm_collision labmm_robot ARGS --cases 12)
# Links the shared counting allocator (it replaces the global operator new/delete): its own
# binary, not run under the sanitizers (which intercept allocation themselves).
labmm_add_test(NAME grasp_no_allocation_test SOURCES grasp_no_allocation_test.cpp LABELS unit
  LIBS labmm_grasp labmm_collision labmm_robot labmm_test_counting_allocator ARGS --cases 20)
# `labmm grasp` in the built-in lab scene: a grasp on the table (the fingers may touch the table
# top, its support) and one sunk into the table (refused: the gripper body would be in it).
if(NOT LABMM_SANITIZE AND TARGET labmm)
  # Exit codes too (expect_output.sh): 0 for a grasp, 1 for an infeasible one.
  add_test(NAME grasp_command_smoke
    COMMAND ${LABMM_EXPECT_OUTPUT} 0 "\"status\":\"ok\".*\"support\":\"table_top\""
      $<TARGET_FILE:labmm> grasp --object-pose "1 0 0 0.65  0 1 0 0.0  0 0 1 0.33  0 0 0 1" --json)
  set_tests_properties(grasp_command_smoke PROPERTIES LABELS unit TIMEOUT 30)
  add_test(NAME grasp_command_collision
    COMMAND ${LABMM_EXPECT_OUTPUT} 1 "\"reason\":\"collision\".*\"status\":\"infeasible\""
      $<TARGET_FILE:labmm> grasp --object-pose "1 0 0 0.6  0 1 0 0.0  0 0 1 0.22  0 0 0 1" --json)
  set_tests_properties(grasp_command_collision PROPERTIES LABELS unit TIMEOUT 30)
endif()
