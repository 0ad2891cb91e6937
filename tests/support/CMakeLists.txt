# The test main and the helpers every test shares (case count and seed from the command line).
add_library(labmm_test_support STATIC src/test_main.cpp src/test_options.cpp)
target_include_directories(labmm_test_support PUBLIC include)
target_link_libraries(labmm_test_support PUBLIC GTest::gtest PRIVATE labmm_build)

# Replaces the global operator new/delete with counting ones (an OBJECT library, so the
# replacement is always linked into the test that asks for it).
add_library(labmm_test_counting_allocator OBJECT src/counting_allocator.cpp)
target_include_directories(labmm_test_counting_allocator PUBLIC include)
target_link_libraries(labmm_test_counting_allocator PRIVATE labmm_build)

# Child processes for the end-to-end tests of the labmm binary (spawn with output to files,
# wait, read; wait for a child's ready line).
add_library(labmm_test_process STATIC src/child_process.cpp)
target_include_directories(labmm_test_process PUBLIC include)
target_link_libraries(labmm_test_process PRIVATE labmm_build)

# A bare 1 kHz SCHED_FIFO sleeper that measures the platform's own wake-ups, so timing tests can
# tell a host that holds the VM back from code that is late (docs/ARCHITECTURE.md, Tests).
if(TARGET labmm_linux)
  add_library(labmm_test_platform_probe STATIC src/platform_wakeup_probe.cpp)
  target_include_directories(labmm_test_platform_probe PUBLIC include)
  target_link_libraries(labmm_test_platform_probe PUBLIC labmm_linux PRIVATE labmm_build
                        Threads::Threads)
endif()

# The wrapper for command-line tests that check what a command printed: it checks the exit code
# too (LABMM_EXPECT_OUTPUT <code> <regex> <command...>). Its own tests: a right text with a wrong
# exit code fails, a wrong text with the right code fails.
set(LABMM_EXPECT_OUTPUT sh ${CMAKE_CURRENT_SOURCE_DIR}/expect_output.sh CACHE INTERNAL "")
add_test(NAME expect_output_passes COMMAND ${LABMM_EXPECT_OUTPUT} 2 "a.*b" sh -c "echo a; echo b; exit 2")
add_test(NAME expect_output_checks_the_exit_code COMMAND ${LABMM_EXPECT_OUTPUT} 0 "ok" sh -c "echo ok; exit 1")
add_test(NAME expect_output_checks_the_text COMMAND ${LABMM_EXPECT_OUTPUT} 0 "ok" sh -c "echo no")
set_tests_properties(expect_output_passes expect_output_checks_the_exit_code
  expect_output_checks_the_text PROPERTIES LABELS unit TIMEOUT 10)
set_tests_properties(expect_output_checks_the_exit_code expect_output_checks_the_text PROPERTIES
  WILL_FAIL TRUE)
