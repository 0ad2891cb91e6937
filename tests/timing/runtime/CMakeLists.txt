# Wall-clock executive on the 2 cores: loose bounds that hold on a noisy shared VM. The figures
# themselves come from bench_exec_jitter. --cases is the run length in seconds. Each attempt runs
# beside a bare 1 kHz sleeper (platform_wakeup_probe) that tells host stalls from a late executive.
labmm_add_test(NAME runtime_wall_clock_timing_test SOURCES wall_clock_timing_test.cpp
               LABELS timing LIBS labmm_linux labmm_test_platform_probe ARGS --cases 20 TIMEOUT 200 SERIAL)
