labmm_add_test(NAME ur_rtde_codec_test SOURCES rtde_codec_test.cpp LABELS unit LIBS labmm_ur SANITIZE)
labmm_add_test(NAME ur_primary_codec_test SOURCES primary_codec_test.cpp LABELS unit LIBS labmm_ur SANITIZE)
labmm_add_test(NAME ur_control_codec_test SOURCES control_codec_test.cpp LABELS unit LIBS labmm_ur SANITIZE)
labmm_add_test(NAME ur_emulator_unit_test SOURCES emulator_unit_test.cpp LABELS unit
  LIBS labmm_ur labmm_sim_ur_emulator SANITIZE)
# robot.arm's ports and PC-side server addresses (links the application library, so it stays
# out of the sanitizer trees).
if(TARGET labmm_firmware)
  labmm_add_test(NAME ur_arm_config_ports_test SOURCES arm_config_ports_test.cpp LABELS unit
    LIBS labmm_firmware ${OpenCV_LIBS})
endif()
labmm_add_test(NAME ur_emulator_fidelity_test SOURCES emulator_fidelity_test.cpp LABELS unit
  LIBS labmm_ur labmm_sim_ur_emulator SANITIZE)
labmm_add_test(NAME ur_trajectory_interface_test SOURCES trajectory_interface_test.cpp
  LABELS unit LIBS labmm_ur labmm_sim_ur_emulator SANITIZE)
