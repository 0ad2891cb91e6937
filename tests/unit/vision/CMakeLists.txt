# core/vision unit tests. Pure logic (pose maths, gates, the generator) is fast and runs under
# the sanitizers too; the OpenCV-heavy ones (renders, detection on photos) run in Release only.
labmm_add_test(NAME vision_geometry_test SOURCES geometry_test.cpp LABELS unit LIBS labmm_vision SANITIZE)
labmm_add_test(NAME vision_renderer_test SOURCES renderer_test.cpp LABELS unit LIBS labmm_vision)
labmm_add_test(NAME vision_real_photo_test SOURCES real_photo_test.cpp LABELS unit LIBS labmm_vision)
labmm_add_test(NAME vision_pose_accuracy_test SOURCES pose_accuracy_test.cpp LABELS unit
               LIBS labmm_vision ARGS --cases 10)
if(TARGET labmm_camera)
  labmm_add_test(NAME camera_recorded_sequence_test SOURCES recorded_sequence_test.cpp LABELS unit
                 LIBS labmm_camera labmm_vision)
endif()
# Issue 4, second round: the depth occlusion mask and the tracker's bounded region search.
labmm_add_test(NAME vision_occlusion_test SOURCES occlusion_test.cpp LABELS unit LIBS labmm_vision
               ARGS --cases 4)
labmm_add_test(NAME vision_region_search_test SOURCES region_search_test.cpp LABELS unit
               LIBS labmm_vision ARGS --cases 3)
# The tracker branch: the refiner's own homography fit, and its savings measured against main's.
labmm_add_test(NAME vision_robust_homography_test SOURCES robust_homography_test.cpp LABELS unit
               LIBS labmm_vision ARGS --cases 200 SANITIZE)
labmm_add_test(NAME vision_refiner_options_test SOURCES refiner_options_test.cpp LABELS unit
               LIBS labmm_vision ARGS --cases 8)
