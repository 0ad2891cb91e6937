labmm_add_benchmark(NAME bench_ur SOURCES bench_ur.cpp
  LIBS labmm_ur labmm_sim_ur_emulator labmm_linux Threads::Threads)
if(TARGET bench_ur)
  target_include_directories(bench_ur PRIVATE ${CMAKE_SOURCE_DIR}/tests/integration/ur ${CMAKE_SOURCE_DIR}/tests/timing/ur)
  target_link_libraries(bench_ur PRIVATE labmm_test_support)
endif()
