# drivers/gripper: the Robotiq Hand-E over Modbus RTU. The driver logic (activation, moves,
# status, faults) sits above core/runtime's RegisterPort; ModbusRtuPort is that port on the robot
# (Debian's libmodbus on the serial device, its exchanges on an I/O thread). The RTU frame codec
# here is the one the simulated Hand-E (drivers/sim/hande) answers with.
find_package(Threads REQUIRED)
labmm_add_library(NAME labmm_gripper DEPS labmm_runtime PRIVATE_DEPS PkgConfig::MODBUS Threads::Threads)
