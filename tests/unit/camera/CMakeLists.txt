# drivers/camera below the device layer: the colour/depth pairing on scripted streams.
labmm_add_test(NAME depth_pairing_source_test SOURCES depth_pairing_source_test.cpp
  LABELS unit LIBS labmm_camera labmm_test_counting_allocator ARGS --cases 300 SANITIZE)

# robot.yaml's depth keys; links the application library, so it stays out of the sanitizer trees.
if(TARGET labmm_firmware)
  labmm_add_test(NAME depth_config_test SOURCES depth_config_test.cpp LABELS unit
    LIBS labmm_firmware ${OpenCV_LIBS})
endif()

labmm_add_test(NAME depth_registration_test SOURCES depth_registration_test.cpp
  LABELS unit LIBS labmm_camera labmm_test_counting_allocator ARGS --cases 6 SANITIZE)
