# The campaign's pure parts: trial seeds and shards, the trial log's reading and repair, the
# summary's statistics. They link the application library, so they stay out of the sanitizer
# trees (which build only module libraries).
if(TARGET labmm_firmware)
  labmm_add_test(NAME campaign_trial_set_test SOURCES trial_set_test.cpp
    LABELS unit LIBS labmm_firmware)
  labmm_add_test(NAME campaign_trial_log_test SOURCES trial_log_test.cpp
    LABELS unit LIBS labmm_firmware)
  labmm_add_test(NAME campaign_summary_test SOURCES campaign_summary_test.cpp
    LABELS unit LIBS labmm_firmware)
endif()
# `labmm campaign submit`'s scripts, chunking and resubmission against a fake Slurm.
if(TARGET labmm_firmware)
  labmm_add_test(NAME campaign_slurm_submitter_test SOURCES slurm_submitter_test.cpp
    LABELS unit LIBS labmm_firmware)
endif()
