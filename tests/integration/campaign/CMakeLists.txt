# `labmm campaign` end to end with a stand-in child (fake_sim_child prints the §3 document as a
# pure function of the seed, or fails on purpose), and with the real `labmm sim` once it exists.
if(TARGET labmm AND NOT LABMM_SANITIZE)
  add_executable(fake_sim_child fake_sim_child.cpp)
  target_link_libraries(fake_sim_child PRIVATE labmm_build nlohmann_json::nlohmann_json)
  labmm_add_test(NAME campaign_cli_test SOURCES campaign_cli_test.cpp LABELS integration
    TIMEOUT 120 LIBS nlohmann_json::nlohmann_json labmm_test_process)
  if(TARGET campaign_cli_test)
    target_include_directories(campaign_cli_test PRIVATE ${CMAKE_SOURCE_DIR}/firmware_like)
    add_dependencies(campaign_cli_test labmm fake_sim_child)
    set_tests_properties(campaign_cli_test PROPERTIES ENVIRONMENT
      "LABMM_BIN=$<TARGET_FILE:labmm>;FAKE_CHILD=$<TARGET_FILE:fake_sim_child>")
  endif()
endif()
# The real child: a two-trial campaign of `labmm sim` (about 40 s of CPU per trial).
if(TARGET labmm AND NOT LABMM_SANITIZE)
  labmm_add_test(NAME campaign_sim_test SOURCES campaign_sim_test.cpp LABELS integration
    TIMEOUT 900 LIBS nlohmann_json::nlohmann_json labmm_test_process)
  if(TARGET campaign_sim_test)
    target_include_directories(campaign_sim_test PRIVATE ${CMAKE_SOURCE_DIR}/firmware_like)
    add_dependencies(campaign_sim_test labmm)
    set_tests_properties(campaign_sim_test PROPERTIES ENVIRONMENT "LABMM_BIN=$<TARGET_FILE:labmm>")
  endif()
endif()
# The fork server's primitive (ChildPool::start_forked) keeps the exec'd children's guarantees.
if(TARGET labmm_firmware AND NOT LABMM_SANITIZE)
  labmm_add_test(NAME child_pool_fork_test SOURCES child_pool_fork_test.cpp LABELS integration
    TIMEOUT 60 LIBS labmm_firmware)
endif()
