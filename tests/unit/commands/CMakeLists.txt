# The shared checks of the labmm sub-commands' input: numeric option validators and the image
# header reader that caps the pixel count before decoding. Single-threaded and ASan-clean; not in
# the sanitizer trees because a binary linking labmm_firmware crashes at start under TSan here
# (not yet diagnosed; the application's other tests are Release-only too).
if(TARGET labmm_firmware)
  labmm_add_test(NAME option_checks_test SOURCES option_checks_test.cpp LABELS unit
    LIBS labmm_firmware)
  labmm_add_test(NAME image_input_test SOURCES image_input_test.cpp LABELS unit
    LIBS labmm_firmware ${OpenCV_LIBS})
endif()
