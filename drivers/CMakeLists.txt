# drivers/: everything that touches the outside world, behind core/runtime's hal interfaces.
foreach(module linux can_wheels ur camera gripper sim)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt")
    add_subdirectory(${module})
  endif()
endforeach()
