# planners/grasp unit tests. The randomised ones take their case count from --cases (CI's counts
# below; a soak runs e.g. build/bin/grasp_selector_test --cases 2000).
labmm_add_test(NAME grasp_family_test SOURCES grasp_family_test.cpp LABELS unit SANITIZE
  LIBS labmm_grasp labmm_robot ARGS --cases 2000)
labmm_add_test(NAME grasp_selector_test SOURCES grasp_selector_test.cpp LABELS unit SANITIZE
  LIBS labmm_grasp labmm_robot ARGS --cases 12)
