# Fast sim logic: the in-memory CAN bus and the scenario files (parser compiled in directly, so
# the test does not pull in the whole application library). Both also run under the sanitizers.
labmm_add_test(NAME memory_can_bus_test SOURCES memory_can_bus_test.cpp
  LABELS unit LIBS labmm_sim SANITIZE)
labmm_add_test(NAME scenario_file_test
  SOURCES scenario_file_test.cpp ${PROJECT_SOURCE_DIR}/firmware_like/config/scenario_file.cpp
    ${PROJECT_SOURCE_DIR}/firmware_like/config/yaml_document.cpp
  LABELS unit LIBS labmm_sim yaml-cpp SANITIZE)
if(TARGET scenario_file_test)
  target_include_directories(scenario_file_test PRIVATE ${PROJECT_SOURCE_DIR}/firmware_like)
  target_compile_definitions(scenario_file_test PRIVATE LABMM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
# The Bullet arm against core/robot's DH model (Release only: Bullet's world is not sanitized).
labmm_add_test(NAME bullet_arm_test SOURCES bullet_arm_test.cpp LABELS unit LIBS labmm_sim)
# The wrist camera's fast renderer against core/vision's reference renderer (~1 s).
labmm_add_test(NAME fast_plane_renderer_test SOURCES fast_plane_renderer_test.cpp
  LABELS unit LIBS labmm_sim)
# Render on demand: late reads are bit-identical, unread frames cost nothing, the geometric
# ground truth equals the rendered ids (~1 s).
labmm_add_test(NAME render_on_demand_test SOURCES render_on_demand_test.cpp
  LABELS unit LIBS labmm_sim)
# FastSensorNoise's statistics against its models (flat frames, < 1 s).
labmm_add_test(NAME fast_sensor_noise_test SOURCES fast_sensor_noise_test.cpp
  LABELS unit LIBS labmm_sim)
# Bullet's allocations are counted through btAlignedAllocSetCustom: the test includes Bullet's
# LinearMath header (float64 build flags from PkgConfig::BULLET).
labmm_add_test(NAME bullet_step_alloc_test SOURCES bullet_step_alloc_test.cpp LABELS unit
  LIBS labmm_sim PkgConfig::BULLET labmm_test_counting_allocator)
# FastSensorNoise's vector paths give the portable path's bytes; its deviates' shape is normal;
# its fixed-point photometry rounds as the model (< 1 s). Also in the sanitizer trees: ASan sees
# the vector paths' loads on odd sizes, UBSan the portable path's integer arithmetic.
labmm_add_test(NAME fast_sensor_noise_paths_test SOURCES fast_sensor_noise_paths_test.cpp
  LABELS unit LIBS labmm_sim SANITIZE)
# The renderer's row-at-a-time blur gives cv::GaussianBlur's bytes (internal header, < 1 s).
labmm_add_test(NAME row_blur_test SOURCES row_blur_test.cpp LABELS unit LIBS labmm_sim)
if(TARGET row_blur_test)
  target_include_directories(row_blur_test PRIVATE ${PROJECT_SOURCE_DIR}/drivers/sim/world/src)
endif()
