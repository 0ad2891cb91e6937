# Unit tests of planners/collision and planners/motion. Seeded randomised cases take their count
# from --cases (CI runs the defaults below; a soak passes a larger count).
labmm_add_test(NAME collision_primitives_test SOURCES collision_primitives_test.cpp
  LABELS unit LIBS labmm_motion ARGS --cases 2000 SANITIZE)
labmm_add_test(NAME arm_collision_test SOURCES arm_collision_test.cpp
  LABELS unit LIBS labmm_motion ARGS --cases 500 SANITIZE)
labmm_add_test(NAME motion_validator_test SOURCES motion_validator_test.cpp
  LABELS unit LIBS labmm_motion ARGS --cases 300 SANITIZE)
labmm_add_test(NAME time_optimal_trajectory_test SOURCES time_optimal_trajectory_test.cpp
  LABELS unit LIBS labmm_motion ARGS --cases 40 SANITIZE)
labmm_add_test(NAME planners_test SOURCES planners_test.cpp
  LABELS unit LIBS labmm_motion ARGS --cases 6 SANITIZE)
# The `labmm plan` command end to end (the binary, good and bad input) and the scene file parser.
labmm_add_test(NAME plan_command_test SOURCES plan_command_test.cpp
  LABELS unit LIBS labmm_firmware)
if(TARGET plan_command_test)
  add_dependencies(plan_command_test labmm)
  target_compile_definitions(plan_command_test PRIVATE
    LABMM_BINARY="$<TARGET_FILE:labmm>"
    LABMM_SCENE_FILE="${PROJECT_SOURCE_DIR}/tests/data/planners/lab_scene.yaml")
endif()
# is_valid() must not allocate; the distance queries' heap use is bounded (counting allocator).
labmm_add_test(NAME arm_collision_alloc_test SOURCES arm_collision_alloc_test.cpp
  LABELS unit LIBS labmm_motion labmm_test_counting_allocator ARGS --cases 300)
