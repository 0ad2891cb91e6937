# Seeded mutation fuzzing of the RTU frame parsers and the simulated slave (which parses what a
# master sends), and of the driver's state machine under random answers (cases / 1000 scenarios of
# 3 s). --cases scales both; CI runs 10^5 (well under a second) from a seed drawn per run
# (--seed random, printed first: replay with --seed <printed>); a soak runs more by hand:
#   build/bin/rtu_parser_fuzz_test --cases 100000000 --seed 7
labmm_add_test(NAME rtu_parser_fuzz_test SOURCES rtu_parser_fuzz_test.cpp
  LABELS fuzz LIBS labmm_sim_hande ARGS --cases 100000 --seed random SANITIZE)
