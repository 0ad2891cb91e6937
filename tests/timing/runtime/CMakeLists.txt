# Wall-clock executive on the 2 cores: loose bounds that hold on a noisy shared VM. The figures
# themselves come from bench_exec_jitter. --cases is the run length in seconds.
labmm_add_test(NAME runtime_wall_clock_timing_test SOURCES wall_clock_timing_test.cpp
               LABELS timing LIBS labmm_linux ARGS --cases 20 TIMEOUT 150 SERIAL)
