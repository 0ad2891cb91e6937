# Seeded random frames into the Puma parser and into a running base controller's bus.
labmm_add_test(NAME can_wheels_fuzz_test SOURCES can_wheels_fuzz_test.cpp
  LABELS fuzz LIBS labmm_can_wheels labmm_sim_puma labmm_linux ARGS --cases 300 SANITIZE)
