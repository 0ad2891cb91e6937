# core/vision: planar object detection (features, matching, homography, gates), pose from the
# homography and depth, frame-to-frame tracking, and the deterministic synthetic RGB-D renderer
# that the benchmark and the simulation's wrist camera share.
# zlib (a dependency of OpenCV itself) reads gzip-compressed example images.
labmm_add_library(NAME labmm_vision DEPS labmm_runtime Eigen3::Eigen ${OpenCV_LIBS} PRIVATE_DEPS ZLIB::ZLIB)
