# drivers/sim/hande: the simulated Robotiq Hand-E. Its registers behave as the gripper's (finger
# motion at the requested speed, contact, gOBJ, faults on request) and it answers real Modbus RTU
# frames, so the same driver code runs against it in-process or through a pseudo-terminal.
find_package(Threads REQUIRED)
labmm_add_library(NAME labmm_sim_hande DEPS labmm_runtime labmm_gripper Threads::Threads)
