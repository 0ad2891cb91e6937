# drivers/can_wheels: the Puma wheel-drive protocol (as on the Ridgeback) and the base
# controller with its watchdogs. Written against core/runtime's CanPort, so the same code runs
# on SocketCAN and on the simulation's socketpair bus.
labmm_add_library(NAME labmm_can_wheels DEPS labmm_runtime labmm_robot)
