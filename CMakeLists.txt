# labmm: the controller of a mobile manipulator in a self-driving chemistry lab.
# One process, one binary (build/bin/labmm); see docs/ARCHITECTURE.md for the layout and rules.
cmake_minimum_required(VERSION 3.25)
project(labmm VERSION 0.1.0 DESCRIPTION "Mobile-manipulator controller" LANGUAGES C CXX)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/toolchain/cmake")
include(LabmmOptions)
include(LabmmWarnings)
include(LabmmDependencies)
include(LabmmTargets)

enable_testing()

# Order is only for readability: targets may name targets defined later.
add_subdirectory(core)
add_subdirectory(planners)
add_subdirectory(drivers)
add_subdirectory(firmware_like)
add_subdirectory(tests)
