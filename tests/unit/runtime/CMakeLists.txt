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
# Replaces the global operator new/delete, so it is a binary of its own and stays out of the
# sanitizer trees (which interpose the allocator themselves).
labmm_add_test(NAME runtime_alloc_test SOURCES no_allocation_test.cpp LABELS unit
               LIBS labmm_runtime ARGS --cases 200000)
