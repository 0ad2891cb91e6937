# robot.yaml checking for `labmm run`: every bad configuration is refused with its key path.
# Links the application library, so it stays out of the sanitizer trees.
if(TARGET labmm_firmware)
  labmm_add_test(NAME robot_config_test SOURCES robot_config_test.cpp LABELS unit
    LIBS labmm_firmware ${OpenCV_LIBS})
  if(TARGET robot_config_test)
    target_compile_definitions(robot_config_test PRIVATE
      LABMM_DOCS_DIR="${CMAKE_SOURCE_DIR}/docs")
  endif()
endif()
# The strict YAML reading under every configuration file (duplicate keys, documents, UTF-8).
if(TARGET labmm_firmware)
  labmm_add_test(NAME yaml_document_test SOURCES yaml_document_test.cpp LABELS unit
    LIBS labmm_firmware)
endif()
# The camera thread of `labmm run` keeps the device's stamps and sequence numbers.
if(TARGET labmm_firmware)
  labmm_add_test(NAME threaded_rgbd_source_test SOURCES threaded_rgbd_source_test.cpp LABELS unit
    LIBS labmm_firmware Threads::Threads)
endif()
