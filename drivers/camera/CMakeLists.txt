# drivers/camera: colour + depth sources behind core/runtime's RgbdSource: a recorded sequence
# (PNG files, for replays and tests) and an OpenCV/V4L2 capture (colour only).
labmm_add_library(NAME labmm_camera DEPS labmm_runtime labmm_vision)
