# core/robot unit tests. The randomised ones take their case count from --cases (CI's counts
# below; a soak runs the binary by hand, e.g. build/bin/ik_round_trip_test --cases 1000000).
labmm_add_test(NAME fk_vs_kdl_test SOURCES fk_vs_kdl_test.cpp LABELS unit
  LIBS labmm_robot orocos-kdl ARGS --cases 10000)
labmm_add_test(NAME ik_round_trip_test SOURCES ik_round_trip_test.cpp LABELS unit SANITIZE
  LIBS labmm_robot ARGS --cases 20000)
labmm_add_test(NAME singularity_test SOURCES singularity_test.cpp LABELS unit SANITIZE
  LIBS labmm_robot)
labmm_add_test(NAME jacobian_test SOURCES jacobian_test.cpp LABELS unit SANITIZE
  LIBS labmm_robot ARGS --cases 300)
labmm_add_test(NAME calibrated_model_test SOURCES calibrated_model_test.cpp LABELS unit SANITIZE
  LIBS labmm_robot ARGS --cases 2000)
labmm_add_test(NAME branch_selection_test SOURCES branch_selection_test.cpp LABELS unit SANITIZE
  LIBS labmm_robot ARGS --cases 2000)
labmm_add_test(NAME frames_geometry_test SOURCES frames_geometry_test.cpp LABELS unit
  LIBS labmm_robot)
# The commands, run as the labmm binary (not SANITIZE: the sanitizer trees do not build labmm).
labmm_add_test(NAME robot_cli_test SOURCES robot_cli_test.cpp LABELS unit
  LIBS labmm_robot nlohmann_json::nlohmann_json ${OpenCV_LIBS})
if(TARGET robot_cli_test AND TARGET labmm)
  target_compile_definitions(robot_cli_test PRIVATE LABMM_BINARY="$<TARGET_FILE:labmm>")
  add_dependencies(robot_cli_test labmm)
endif()
labmm_add_test(NAME allocation_free_test SOURCES allocation_free_test.cpp LABELS unit
  LIBS labmm_robot labmm_test_counting_allocator)
labmm_add_test(NAME dh_model_test SOURCES dh_model_test.cpp LABELS unit SANITIZE
  LIBS labmm_robot ARGS --cases 10000)
labmm_add_test(NAME sin_cos_test SOURCES sin_cos_test.cpp LABELS unit SANITIZE
  LIBS labmm_robot ARGS --cases 200000)
