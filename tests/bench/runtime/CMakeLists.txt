# Runtime benchmarks. Each is built only when its peers are found (./toolchain/dev bench installs
# them): bench_rings against the SPSC queues of Boost.Lockfree and moodycamel (readerwriterqueue),
# bench_exec_jitter against cyclictest (rt-tests).
if(LABMM_HAVE_BOOST_LOCKFREE AND LABMM_HAVE_READERWRITERQUEUE)
  labmm_add_benchmark(NAME bench_rings SOURCES bench_rings.cpp LIBS labmm_linux)
  if(TARGET bench_rings)
    target_include_directories(bench_rings SYSTEM PRIVATE ${Boost_INCLUDE_DIRS}
                               ${LABMM_READERWRITERQUEUE_DIR})
    # The peers' headers trip GCC 12's -Wnull-dereference after inlining; a SYSTEM include does
    # not hide middle-end warnings, so it is turned off for this peer-only target.
    set_source_files_properties(bench_rings.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
    add_dependencies(labmm_peer_benchmarks bench_rings)
  endif()
endif()
if(LABMM_HAVE_CYCLICTEST)
  labmm_add_benchmark(NAME bench_exec_jitter SOURCES bench_exec_jitter.cpp LIBS labmm_linux)
  if(TARGET bench_exec_jitter)
    target_compile_definitions(bench_exec_jitter PRIVATE LABMM_CYCLICTEST_PATH="${LABMM_CYCLICTEST}")
    add_dependencies(labmm_peer_benchmarks bench_exec_jitter)
  endif()
endif()
