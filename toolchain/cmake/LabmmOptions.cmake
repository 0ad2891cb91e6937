# Build-wide settings. Project targets get their flags from the labmm_build INTERFACE target
# (LabmmWarnings.cmake), never from global flags, so dependencies compile as Debian ships them.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")

# "address,undefined" or "thread"; empty for a normal build. Sanitizer trees build only the
# targets of tests marked SANITIZE (target labmm_sanitize_tests), to keep CI short.
set(LABMM_SANITIZE "" CACHE STRING "Sanitizers for project targets (address,undefined | thread)")
option(LABMM_BENCHMARKS "Build benchmark targets (build/bin/bench_*)" ON)
# The benchmark peers (OMPL, ViSP, Boost.Lockfree, readerwriterqueue, cyclictest) are looked for
# only when this is ON (`./toolchain/dev bench` turns it on). OFF, the tree is the same whatever
# else the machine has installed, so a developer's and CI's default build is a fresh machine's.
option(LABMM_WITH_PEERS "Look for the benchmark peers and build the benchmarks that need them" OFF)
