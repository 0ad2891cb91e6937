# Runtime core: topics, task table analysis, executive in virtual time, the no-allocation proof.
# Case counts below are CI's; a soak passes a larger --cases by hand.
labmm_add_test(NAME runtime_ring_test SOURCES ring_test.cpp LABELS unit LIBS labmm_runtime
               ARGS --cases 200000 SANITIZE)
labmm_add_test(NAME runtime_latest_test SOURCES latest_test.cpp LABELS unit LIBS labmm_runtime
               ARGS --cases 100000 SANITIZE)
labmm_add_test(NAME runtime_task_table_test SOURCES task_table_test.cpp log_histogram_test.cpp
               LABELS unit LIBS labmm_runtime ARGS --cases 300 SANITIZE)
labmm_add_test(NAME runtime_executive_test SOURCES virtual_executive_test.cpp LABELS unit
               LIBS labmm_runtime ARGS --cases 200 SANITIZE)
# Links the shared counting allocator (it replaces the global operator new/delete), so it is a
# binary of its own and stays out of the sanitizer trees (which interpose the allocator).
labmm_add_test(NAME runtime_alloc_test SOURCES no_allocation_test.cpp LABELS unit
               LIBS labmm_runtime labmm_test_counting_allocator ARGS --cases 200000)
# The reference task table is feasible and `labmm exec-demo` runs it (2 s simulated, unpaced)
# without a deadline miss. The product binary is not built in the sanitizer trees.
if(NOT LABMM_SANITIZE AND TARGET labmm)
  add_test(NAME runtime_exec_demo_smoke COMMAND ${LABMM_EXPECT_OUTPUT} 0 "\"frames\": 1000"
    $<TARGET_FILE:labmm> exec-demo --duration 2 --speed 0 --json)
  set_tests_properties(runtime_exec_demo_smoke PROPERTIES LABELS unit TIMEOUT 60
    FAIL_REGULAR_EXPRESSION "\"deadline_misses\": [1-9]")
endif()
# The run hash: order, frames, values, padding, per-topic lanes, complete field lists.
labmm_add_test(NAME runtime_topic_log_test SOURCES topic_log_test.cpp LABELS unit
               LIBS labmm_runtime ARGS --cases 300 SANITIZE)
# The topic table: each broken rule is refused naming the topic; the topic set hashes only the
# hashed rows.
labmm_add_test(NAME runtime_topic_table_test SOURCES topic_table_test.cpp LABELS unit
               LIBS labmm_runtime SANITIZE)
