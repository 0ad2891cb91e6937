# The shared test main's skip line: what makes CTest count a skipped binary as skipped.
labmm_add_test(NAME skip_marker_test SOURCES skip_marker_test.cpp LABELS unit SANITIZE)
