# The real driver on real libmodbus RTU code, against the simulated Hand-E on the master side of
# a pseudo-terminal. About 3 s in all (115200 baud over a pty is fast; the slowest case waits out
# three 30 ms response timeouts). Also under TSan: the I/O thread and the server thread.
labmm_add_test(NAME hande_pty_test SOURCES hande_pty_test.cpp
  LABELS integration LIBS labmm_gripper labmm_sim_hande labmm_linux TIMEOUT 120 SANITIZE)
