# The labmm binary on bad input and under signals (issue 18): a table of argv and the expected exit
# code and message, a property test that runs every sub-command's numeric options through
# generated bad values (its case count from --cases; CI's 49 visit each of the 49 options once,
# every class of bad value among them; --cases 343 visits every option with every class), and
# SIGINT/SIGTERM against the long-running commands. Each test runs the real binary as a child.
if(TARGET labmm AND NOT LABMM_SANITIZE)
  foreach(t cli_bad_input_test cli_option_property_test cli_interrupt_test)
    set(_args "")
    if(t STREQUAL "cli_option_property_test")
      set(_args ARGS --cases 49)
    endif()
    labmm_add_test(NAME ${t} SOURCES ${t}.cpp LABELS integration TIMEOUT 180
      LIBS nlohmann_json::nlohmann_json labmm_test_process ${OpenCV_LIBS} ${_args})
    if(TARGET ${t})
      add_dependencies(${t} labmm)
      set_tests_properties(${t} PROPERTIES ENVIRONMENT
        "LABMM_BIN=$<TARGET_FILE:labmm>;LABMM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
    endif()
  endforeach()
endif()
