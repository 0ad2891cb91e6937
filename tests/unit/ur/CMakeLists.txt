labmm_add_test(NAME ur_rtde_codec_test SOURCES rtde_codec_test.cpp LABELS unit LIBS labmm_ur SANITIZE)
labmm_add_test(NAME ur_primary_codec_test SOURCES primary_codec_test.cpp LABELS unit LIBS labmm_ur SANITIZE)
labmm_add_test(NAME ur_control_codec_test SOURCES control_codec_test.cpp LABELS unit LIBS labmm_ur SANITIZE)
labmm_add_test(NAME ur_emulator_unit_test SOURCES emulator_unit_test.cpp LABELS unit
  LIBS labmm_ur labmm_sim_ur_emulator SANITIZE)
