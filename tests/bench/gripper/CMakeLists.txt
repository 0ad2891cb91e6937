# bench_gripper: what the gripper costs the cyclic path and how fast the link is.
#   ./toolchain/dev bench gripper
labmm_add_benchmark(NAME bench_gripper SOURCES bench_gripper.cpp
  LIBS labmm_gripper labmm_sim_hande labmm_linux PkgConfig::MODBUS)
