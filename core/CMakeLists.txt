# core/: shared by everyone. Eigen and the standard library only (vision: + OpenCV).
foreach(module runtime robot vision)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt")
    add_subdirectory(${module})
  endif()
endforeach()
