# drivers/linux on this kernel's loopback: the TCP streams the UR driver and emulator talk over.
labmm_add_test(NAME linux_tcp_stream_test SOURCES tcp_stream_test.cpp LABELS unit
               LIBS labmm_linux SANITIZE)
