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
