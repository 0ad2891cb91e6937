# The UR controller emulator: RTDE, primary/secondary, dashboard servers and an interpreter for
# labmm's own external-control URScript, over a joint-space model of the UR5e (or UR5/CB3).
labmm_add_library(NAME labmm_sim_ur_emulator DEPS labmm_runtime labmm_ur)
target_compile_features(labmm_sim_ur_emulator PUBLIC cxx_std_20)
