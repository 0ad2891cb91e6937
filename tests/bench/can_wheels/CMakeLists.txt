# bench_can: CAN frame throughput through the socketpair port + Puma codec (against raw
# send/recv of struct can_frame on the same socketpair), and CPU per base-controller cycle.
labmm_add_benchmark(NAME bench_can SOURCES bench_can.cpp
  LIBS labmm_can_wheels labmm_sim_puma labmm_linux)
