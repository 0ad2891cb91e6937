# firmware_like/: the application. Topic table, task table, tasks, wiring, configuration and the
# labmm binary. The only place that names concrete backends (linux or sim).
file(GLOB_RECURSE _firmware_sources CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/tasks/*.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/wiring/*.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/config/*.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/mission/*.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/campaign/*.cpp")
add_library(labmm_firmware STATIC ${_firmware_sources})
# The sub-commands compile in batches of six (a unity build): each includes CLI11, whose header
# alone costs ~8 s of CPU per translation unit at -O3 (its validators are namespace-scope objects
# built in every unit), a third of the labmm binary's compile on a fresh machine. Six keeps an
# edit's rebuild short; other folders compile file by file.
set_target_properties(labmm_firmware PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
foreach(_src ${_firmware_sources})
  if(NOT _src MATCHES "/commands/[^/]+[.]cpp$")
    set_source_files_properties(${_src} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  endif()
endforeach()
target_include_directories(labmm_firmware PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
# zlib: detect reads gzip-compressed images as labmm_vision does (commands/image_input.cpp).
target_link_libraries(labmm_firmware PRIVATE ZLIB::ZLIB)
target_link_libraries(labmm_firmware PUBLIC CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp spdlog::spdlog
  PRIVATE labmm_build)
# Every module library that exists is linked; modules appear as their issues land.
foreach(module labmm_runtime labmm_robot labmm_vision labmm_collision labmm_motion labmm_grasp
               labmm_linux labmm_can_wheels labmm_ur labmm_camera labmm_gripper
               labmm_sim_ur_emulator labmm_sim_puma labmm_sim_hande labmm_sim)
  if(TARGET ${module})
    target_link_libraries(labmm_firmware PUBLIC ${module})
  endif()
endforeach()

add_executable(labmm app/main.cpp)
target_link_libraries(labmm PRIVATE labmm_build labmm_firmware)
