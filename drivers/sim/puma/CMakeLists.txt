# drivers/sim/puma: simulated Puma wheel drives. They decode the real frames the base controller
# sends (through labmm_can_wheels' codec), integrate the wheel speeds and positions the
# simulation's base moves by, answer the polls, and inject faults.
labmm_add_library(NAME labmm_sim_puma DEPS labmm_runtime labmm_can_wheels)
