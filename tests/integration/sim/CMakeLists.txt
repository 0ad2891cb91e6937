# SimCell through the real drivers (UR, base, Hand-E) and its camera. Kinematic physics.
labmm_add_test(NAME sim_cell_drivers_test SOURCES sim_cell_drivers_test.cpp
  LABELS integration LIBS labmm_sim TIMEOUT 300)
labmm_add_test(NAME camera_truth_test SOURCES camera_truth_test.cpp
  LABELS integration LIBS labmm_sim TIMEOUT 120)
