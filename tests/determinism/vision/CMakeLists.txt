# Perception is deterministic: the same seed gives the same frames and bit-identical poses.
labmm_add_test(NAME vision_determinism_test SOURCES perception_determinism_test.cpp LABELS determinism
               LIBS labmm_vision)
# Features extracted elsewhere (a cache) give the same detections as extracting them here.
labmm_add_test(NAME template_features_test SOURCES template_features_test.cpp LABELS determinism
               LIBS labmm_vision)
