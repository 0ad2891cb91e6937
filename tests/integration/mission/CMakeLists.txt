# The mission end to end in the simulation (SimCell), in virtual time. CI runs the default scene
# (about 23 s simulated); a soak passes --cases N for N-1 randomised trials more.
if(TARGET labmm_firmware AND TARGET labmm_sim)
  labmm_add_test(NAME mission_sim_test SOURCES mission_sim_test.cpp LABELS integration
                 LIBS labmm_firmware ARGS --cases 1 TIMEOUT 600)
endif()
# The device and mission tasks allocate nothing after init (counting allocator, 7 s simulated).
if(TARGET labmm_firmware AND TARGET labmm_sim)
  labmm_add_test(NAME mission_no_alloc_test SOURCES mission_no_alloc_test.cpp LABELS integration
                 LIBS labmm_firmware labmm_test_counting_allocator TIMEOUT 300)
endif()
