# drivers/camera below the device layer: the colour/depth pairing on scripted streams.
labmm_add_test(NAME depth_pairing_source_test SOURCES depth_pairing_source_test.cpp
  LABELS unit LIBS labmm_camera labmm_test_counting_allocator ARGS --cases 300 SANITIZE)
