# drivers/can_wheels and the CAN ports of drivers/linux: codec, ports, base controller against
# simulated drives in virtual time. All fast and deterministic: also run under the sanitizers.
labmm_add_test(NAME puma_codec_test SOURCES puma_codec_test.cpp
  LABELS unit LIBS labmm_can_wheels ARGS --cases 20000 SANITIZE)
labmm_add_test(NAME can_ports_test SOURCES can_ports_test.cpp
  LABELS unit LIBS labmm_linux SANITIZE)
labmm_add_test(NAME base_controller_test SOURCES base_controller_test.cpp
  LABELS unit LIBS labmm_can_wheels labmm_sim_puma labmm_linux labmm_test_counting_allocator SANITIZE)
# The firmware tasks are compiled in directly (not labmm_firmware with every command), so the
# sanitizer trees build only what this test needs.
labmm_add_test(NAME base_task_test
  SOURCES base_task_test.cpp "${PROJECT_SOURCE_DIR}/firmware_like/tasks/base_task.cpp"
  LABELS unit LIBS labmm_can_wheels labmm_sim_puma labmm_linux labmm_test_counting_allocator SANITIZE)
if(TARGET base_task_test)
  target_include_directories(base_task_test PRIVATE "${PROJECT_SOURCE_DIR}/firmware_like")
endif()
