# The UR controller emulator: RTDE, primary/secondary, dashboard servers and an interpreter for
# labmm's own external-control URScript, over a joint-space model of the UR5e (or UR5/CB3).
# actual_TCP_pose and the primary interface's DH tables come from core/robot's models.
labmm_add_library(NAME labmm_sim_ur_emulator DEPS labmm_runtime labmm_ur labmm_robot)
