# planners/: pure computation on core; FCL and NLopt stay inside .cpp files.
foreach(module collision motion grasp)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt")
    add_subdirectory(${module})
  endif()
endforeach()
