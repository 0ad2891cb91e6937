labmm_add_test(NAME ur_driver_emulator_test SOURCES driver_emulator_test.cpp
  LABELS integration LIBS labmm_ur labmm_sim_ur_emulator SANITIZE)
