# bench_depth_registration: labmm's DepthRegistration beside OpenCV's rgbd::registerDepth (the
# contrib module Debian ships with OpenCV), on the same analytic D435-like scene.
if(TARGET opencv_rgbd)
  labmm_add_benchmark(NAME bench_depth_registration SOURCES bench_depth_registration.cpp
    LIBS labmm_camera opencv_rgbd)
endif()
