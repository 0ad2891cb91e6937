# drivers/sim: the simulation. One library per simulated device, each speaking the real protocol
# of the device it stands in for, plus the Bullet world (the only place Bullet is used).
#   ur_emulator/  the UR controller (RTDE, primary, dashboard; runs labmm's URScript side)
#   puma/         the Ridgeback's CAN wheel drives
#   hande/        the Robotiq Hand-E's Modbus registers
#   world/        the Bullet world, lock-step clock, RGB-D camera (perception's renderer)
foreach(device ur_emulator puma hande world)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${device}/CMakeLists.txt")
    add_subdirectory(${device})
  endif()
endforeach()
