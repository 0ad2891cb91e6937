# Every third-party dependency, found once, from Debian bookworm's packages
# (toolchain/packages/*.txt lists them; toolchain/dev installs what is missing).
# No network at build time: nothing here downloads.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc features2d flann calib3d imgcodecs video videoio)
# Bullet's own CMake config gives relative paths; its float64 pkg-config file is right and
# defines BT_USE_DOUBLE_PRECISION.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(fcl REQUIRED)
# Two configs share the name NLopt; the C++ one lives in its own folder.
find_package(NLopt REQUIRED CONFIG PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx NO_DEFAULT_PATH)
find_package(nlohmann_json REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
pkg_check_modules(MODBUS REQUIRED IMPORTED_TARGET libmodbus)
# gzip-compressed images (opencv-doc ships some example photos as *.gz).
find_package(ZLIB REQUIRED)

# Tests.
find_package(GTest REQUIRED)
find_package(orocos_kdl REQUIRED)   # independent FK/IK reference for core/robot tests

# Benchmarks. Peers that exist only for comparison are looked for only with LABMM_WITH_PEERS
# (`./toolchain/dev bench` installs them and turns it on); a benchmark that needs one is built
# only when it is found. Without the option every LABMM_HAVE_* stays OFF, whatever the machine
# has installed.
set(LABMM_HAVE_BOOST_LOCKFREE OFF)
set(LABMM_HAVE_READERWRITERQUEUE OFF)
set(LABMM_HAVE_OMPL OFF)
set(LABMM_HAVE_VISP OFF)
set(LABMM_HAVE_CYCLICTEST OFF)
if(LABMM_WITH_PEERS)
  find_package(Boost 1.74 QUIET)                                   # Boost.Lockfree (headers)
  if(Boost_FOUND AND EXISTS "${Boost_INCLUDE_DIRS}/boost/lockfree/spsc_queue.hpp")
    set(LABMM_HAVE_BOOST_LOCKFREE ON)
  endif()
  # moodycamel's SPSC queue (<readerwriterqueue/readerwriterqueue.h>).
  find_path(LABMM_READERWRITERQUEUE_DIR readerwriterqueue/readerwriterqueue.h)
  if(LABMM_READERWRITERQUEUE_DIR)
    set(LABMM_HAVE_READERWRITERQUEUE ON)
  endif()
  find_package(ompl QUIET)
  if(ompl_FOUND)
    set(LABMM_HAVE_OMPL ON)
  endif()
  # ViSP's config sets CMAKE_CXX_STANDARD to 17 and appends -fopenmp to CMAKE_CXX_FLAGS in our
  # scope; neither may leak into labmm's targets, so both are restored after it.
  set(_labmm_cxx_flags "${CMAKE_CXX_FLAGS}")
  set(_labmm_cxx_standard "${CMAKE_CXX_STANDARD}")
  find_package(VISP QUIET COMPONENTS vision)
  set(CMAKE_CXX_FLAGS "${_labmm_cxx_flags}")
  set(CMAKE_CXX_STANDARD "${_labmm_cxx_standard}")
  if(VISP_FOUND)
    set(LABMM_HAVE_VISP ON)
  endif()
  find_program(LABMM_CYCLICTEST cyclictest)
  if(LABMM_CYCLICTEST)
    set(LABMM_HAVE_CYCLICTEST ON)
  endif()
endif()
# The same list as a file, for `./toolchain/dev test`'s peer tree to check.
file(WRITE "${CMAKE_BINARY_DIR}/labmm-peers.txt" "boost.lockfree=${LABMM_HAVE_BOOST_LOCKFREE}\nreaderwriterqueue=${LABMM_HAVE_READERWRITERQUEUE}\nompl=${LABMM_HAVE_OMPL}\nvisp=${LABMM_HAVE_VISP}\ncyclictest=${LABMM_HAVE_CYCLICTEST}\n")
message(STATUS "labmm peers (LABMM_WITH_PEERS=${LABMM_WITH_PEERS}): boost.lockfree=${LABMM_HAVE_BOOST_LOCKFREE} readerwriterqueue=${LABMM_HAVE_READERWRITERQUEUE} ompl=${LABMM_HAVE_OMPL} visp=${LABMM_HAVE_VISP} cyclictest=${LABMM_HAVE_CYCLICTEST}")
