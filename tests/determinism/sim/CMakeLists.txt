# The world's determinism: state_hash() trajectories, in-process and across processes.
# The bullet variant runs the same binary with LABMM_SIM_ENGINE=bullet.
labmm_add_test(NAME sim_determinism_test SOURCES sim_determinism_test.cpp
  LABELS determinism LIBS labmm_sim TIMEOUT 300)
if(TARGET sim_determinism_test)
  target_include_directories(sim_determinism_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration/sim)
endif()
if(TARGET sim_determinism_test)
  add_test(NAME sim_determinism_bullet_test COMMAND sim_determinism_test)
  set_tests_properties(sim_determinism_bullet_test PROPERTIES LABELS determinism TIMEOUT 300
    ENVIRONMENT LABMM_SIM_ENGINE=bullet SKIP_REGULAR_EXPRESSION "labmm test skipped: ")
endif()
