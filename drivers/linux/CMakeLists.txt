# drivers/linux: the only place that includes OS headers. SocketCAN and socketpair CAN ports,
# TCP sockets, the monotonic clock, real-time threads (SCHED_FIFO, affinity, mlockall).
labmm_add_library(NAME labmm_linux DEPS labmm_runtime Threads::Threads)
