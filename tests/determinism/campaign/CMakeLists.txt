# The campaign's fork server changes no result: a forked trial equals `labmm sim` in a fresh
# process, and a warm template-feature cache equals a cold one (short trials: up to tracking).
if(TARGET labmm AND NOT LABMM_SANITIZE)
  labmm_add_test(NAME fork_server_sameness_test SOURCES fork_server_sameness_test.cpp
    LABELS determinism TIMEOUT 300 LIBS nlohmann_json::nlohmann_json labmm_test_process)
  if(TARGET fork_server_sameness_test)
    target_include_directories(fork_server_sameness_test PRIVATE ${CMAKE_SOURCE_DIR}/firmware_like)
    add_dependencies(fork_server_sameness_test labmm)
    set_tests_properties(fork_server_sameness_test PROPERTIES ENVIRONMENT
      "LABMM_BIN=$<TARGET_FILE:labmm>")
  endif()
endif()
if(TARGET labmm_firmware AND TARGET labmm_sim)
  labmm_add_test(NAME template_feature_cache_test SOURCES template_feature_cache_test.cpp
    LABELS determinism TIMEOUT 300 LIBS labmm_firmware)
endif()
