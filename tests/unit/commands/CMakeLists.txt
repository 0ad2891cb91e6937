# The shared checks of the labmm sub-commands' input: numeric option validators and the image
# header reader that caps the pixel count before decoding.
if(TARGET labmm_firmware)
  labmm_add_test(NAME option_checks_test SOURCES option_checks_test.cpp LABELS unit
    LIBS labmm_firmware SANITIZE)
  labmm_add_test(NAME image_input_test SOURCES image_input_test.cpp LABELS unit
    LIBS labmm_firmware ${OpenCV_LIBS} SANITIZE)
endif()
