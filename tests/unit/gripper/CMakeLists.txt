# Gripper unit tests: the RTU codec, the register map and scaling, the simulated Hand-E and the
# driver's state machine against it (manual time, in-process port). Fast and deterministic, so
# they also run under ASan+UBSan and TSan.
labmm_add_test(NAME rtu_codec_test SOURCES rtu_codec_test.cpp
  LABELS unit LIBS labmm_gripper SANITIZE)
labmm_add_test(NAME hande_registers_test SOURCES hande_registers_test.cpp
  LABELS unit LIBS labmm_gripper SANITIZE)
labmm_add_test(NAME simulated_hande_test SOURCES simulated_hande_test.cpp
  LABELS unit LIBS labmm_sim_hande SANITIZE)
labmm_add_test(NAME hande_driver_test SOURCES hande_driver_test.cpp
  LABELS unit LIBS labmm_sim_hande SANITIZE)
# Replaces the global operator new to count allocations, so it stays out of the sanitizer trees.
labmm_add_test(NAME hande_driver_no_alloc_test SOURCES hande_driver_no_alloc_test.cpp
  LABELS unit LIBS labmm_sim_hande labmm_test_counting_allocator)
labmm_add_test(NAME hande_stream_server_test SOURCES hande_stream_server_test.cpp
  LABELS unit LIBS labmm_sim_hande SANITIZE)
# The executive's gripper task (firmware_like/tasks) on the simulated Hand-E at 10 Hz, LET topics.
# It links the application library, so it stays out of the sanitizer trees (which build only the
# module libraries their tests need).
if(TARGET labmm_firmware)
  labmm_add_test(NAME gripper_task_test SOURCES gripper_task_test.cpp
    LABELS unit LIBS labmm_firmware labmm_sim_hande)
endif()
