# drivers/ur: the UR arm over its socket interfaces. RTDE (30004), primary (30001) and dashboard
# (29999) clients, the PC-side reverse / trajectory / script-command / script-sender servers, the
# external-control URScript program, and the UrDriver facade stepped by the arm task. Talks only
# through core/runtime's ConnectableStream, so the same code runs on TCP and in memory.
labmm_add_library(NAME labmm_ur DEPS labmm_runtime)
# find_package(VISP) in LabmmDependencies.cmake resets CMAKE_CXX_STANDARD to 17 for the whole
# tree; the hal headers need C++20 (std::span). Require it on the targets this area uses until
# the foundation fixes it (reported to the lead).
target_compile_features(labmm_ur PUBLIC cxx_std_20)
if(TARGET labmm_linux)
  get_target_property(_linux_type labmm_linux TYPE)
  if(NOT _linux_type STREQUAL "INTERFACE_LIBRARY")
    target_compile_features(labmm_linux PUBLIC cxx_std_20)
  endif()
endif()
