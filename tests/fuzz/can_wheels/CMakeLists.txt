# Seeded random frames into the Puma parser and into a running base controller's bus. CI draws
# a new seed each run (--seed random) and the test prints it: replay with --seed <printed>.
labmm_add_test(NAME can_wheels_fuzz_test SOURCES can_wheels_fuzz_test.cpp
  LABELS fuzz LIBS labmm_can_wheels labmm_sim_puma labmm_linux ARGS --cases 300 --seed random SANITIZE)
