# Perception end to end: tracking a moving, occluded object through the renderer, and the
# `labmm detect` command line on real photos and bad inputs.
labmm_add_test(NAME vision_tracking_test SOURCES tracking_test.cpp LABELS integration
               LIBS labmm_vision ARGS --cases 2)
if(TARGET labmm)
  labmm_add_test(NAME vision_detect_cli_test SOURCES detect_cli_test.cpp LABELS integration
                 LIBS labmm_vision nlohmann_json::nlohmann_json)
  target_compile_definitions(vision_detect_cli_test PRIVATE LABMM_BINARY="$<TARGET_FILE:labmm>")
  add_dependencies(vision_detect_cli_test labmm)
endif()
