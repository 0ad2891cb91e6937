# Seeded mutation fuzzing of every UR parser. CI runs 20 000 inputs per parser from a seed drawn
# per run (--seed random, printed first: replay with --seed <printed>); the soak is
#   build/bin/ur_parser_fuzz_test --cases 1000000
labmm_add_test(NAME ur_parser_fuzz_test SOURCES parser_fuzz_test.cpp LABELS fuzz
  LIBS labmm_ur labmm_sim_ur_emulator SANITIZE ARGS --cases 20000 --seed random TIMEOUT 600)
