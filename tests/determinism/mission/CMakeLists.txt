# Same seed → same run hash; another seed → another (three 4 s simulated runs).
if(TARGET labmm_firmware AND TARGET labmm_sim)
  labmm_add_test(NAME mission_hash_test SOURCES mission_hash_test.cpp LABELS determinism
                 LIBS labmm_firmware TIMEOUT 300)
endif()
