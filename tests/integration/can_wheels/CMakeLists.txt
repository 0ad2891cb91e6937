# can-qemu: the SocketCAN port, Puma codec and base controller on a real kernel CAN stack.
# The guest binary is linked statically and booted in QEMU (toolchain/qemu/run_can_qemu.sh),
# since this machine's kernel has no AF_CAN. The kernel .deb is downloaded once and cached
# (~/.cache/labmm/qemu, or $LABMM_QEMU_CACHE). Not part of the sanitizer trees.
if(NOT LABMM_SANITIZE)
  add_executable(can_qemu_guest_test can_qemu_guest_test.cpp)
  target_link_libraries(can_qemu_guest_test PRIVATE labmm_build labmm_test_support
    labmm_can_wheels labmm_sim_puma labmm_linux)
  target_link_options(can_qemu_guest_test PRIVATE -static)
  add_test(NAME can_qemu
    COMMAND "${PROJECT_SOURCE_DIR}/toolchain/qemu/run_can_qemu.sh"
            $<TARGET_FILE:can_qemu_guest_test> "${CMAKE_CURRENT_BINARY_DIR}/qemu")
  set_tests_properties(can_qemu PROPERTIES LABELS can-qemu TIMEOUT 240 SKIP_RETURN_CODE 77
    SKIP_REGULAR_EXPRESSION "labmm test skipped: ")
endif()

labmm_add_test(NAME base_sim_scenario_test SOURCES base_sim_scenario_test.cpp
  LABELS integration LIBS labmm_can_wheels labmm_sim_puma labmm_linux ARGS --cases 6)
