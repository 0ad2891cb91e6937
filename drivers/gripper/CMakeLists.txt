# drivers/gripper: the Robotiq Hand-E over Modbus RTU. The driver logic (activation, moves,
# status, faults) sits above core/runtime's RegisterPort; ModbusRtuPort is that port on the robot
# (Debian's libmodbus on the serial device, its exchanges on an I/O thread). The RTU frame codec
# here is the one the simulated Hand-E (drivers/sim/hande) answers with.
find_package(Threads REQUIRED)
labmm_add_library(NAME labmm_gripper DEPS labmm_runtime PRIVATE_DEPS PkgConfig::MODBUS Threads::Threads)
# ViSP's CMake config lowers CMAKE_CXX_STANDARD to 17 for everything configured after it; C++20
# must therefore be a usage requirement. The runtime branch puts it on labmm_runtime (which every
# module links); until that is on main these two lines keep this module (and the pty pair it
# adds to labmm_linux) building. Harmless duplicates afterwards.
target_compile_features(labmm_gripper PUBLIC cxx_std_20)
if(TARGET labmm_linux)
  target_compile_features(labmm_linux PUBLIC cxx_std_20)
endif()
