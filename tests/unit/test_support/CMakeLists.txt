# The shared test main's skip line: what makes CTest count a skipped binary as skipped.
labmm_add_test(NAME skip_marker_test SOURCES skip_marker_test.cpp LABELS unit SANITIZE)
# The shared test main's options (tests/support): --seed random for the fuzz tests.
labmm_add_test(NAME test_options_test SOURCES test_options_test.cpp LABELS unit)
# The counting allocator sees operator new and malloc/calloc/realloc/aligned forms alike. It
# replaces the allocator, so not in the sanitizer trees (labmm_add_test leaves it out there).
labmm_add_test(NAME counting_allocator_test SOURCES counting_allocator_test.cpp LABELS unit
               LIBS labmm_test_counting_allocator)
# The timing tests' proportional excuse (header-only arithmetic).
labmm_add_test(NAME timing_excuse_test SOURCES timing_excuse_test.cpp LABELS unit)
