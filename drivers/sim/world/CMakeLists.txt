# drivers/sim/world: the simulated lab cell (SimCell). It composes the simulated devices (UR
# emulator, Puma drives, Hand-E) with the cell's physics and the wrist camera, lock-stepped with
# the executive's virtual clock. The only place Bullet is used (Debian's float64 build:
# bullet-float64.pc defines BT_USE_DOUBLE_PRECISION, kept private to this library's sources).
labmm_add_library(NAME labmm_sim
  DEPS labmm_runtime labmm_robot labmm_vision labmm_can_wheels labmm_ur labmm_gripper
       labmm_sim_ur_emulator labmm_sim_puma labmm_sim_hande Eigen3::Eigen ${OpenCV_LIBS}
  PRIVATE_DEPS PkgConfig::BULLET)
