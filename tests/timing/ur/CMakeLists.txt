labmm_add_test(NAME ur_tcp_loopback_timing_test SOURCES tcp_loopback_timing_test.cpp LABELS timing
                   LIBS labmm_ur labmm_sim_ur_emulator labmm_linux labmm_test_platform_probe Threads::Threads SERIAL
                       TIMEOUT 120)
