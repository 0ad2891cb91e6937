# core/robot unit tests. The randomised ones take their case count from --cases (CI's counts
# below; a soak runs the binary by hand, e.g. build/bin/ik_round_trip_test --cases 1000000).
labmm_add_test(NAME fk_vs_kdl_test SOURCES fk_vs_kdl_test.cpp LABELS unit
  LIBS labmm_robot orocos-kdl ARGS --cases 10000)
labmm_add_test(NAME ik_round_trip_test SOURCES ik_round_trip_test.cpp LABELS unit SANITIZE
  LIBS labmm_robot ARGS --cases 20000)
