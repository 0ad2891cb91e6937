# drivers/ur: the UR arm over its socket interfaces. RTDE (30004), primary (30001) and dashboard
# (29999) clients, the PC-side reverse / trajectory / script-command / script-sender servers, the
# external-control URScript program, and the UrDriver facade stepped by the arm task. Talks only
# through core/runtime's ConnectableStream, so the same code runs on TCP and in memory.
# core/robot: the primary interface's KinematicsInfo becomes the calibrated model.
labmm_add_library(NAME labmm_ur DEPS labmm_runtime labmm_robot)
