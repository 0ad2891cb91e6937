# The mission's state machine with fake inputs, and the allocation proof of its cyclic tasks.
if(TARGET labmm_firmware)
  labmm_add_test(NAME mission_logic_test SOURCES mission_logic_test.cpp LABELS unit
                 LIBS labmm_firmware)
endif()
# Randomised trials are possible scenes: a book drawn into an instrument is redrawn.
if(TARGET labmm_firmware)
  labmm_add_test(NAME mission_trial_draw_test SOURCES trial_draw_test.cpp LABELS unit
                 LIBS labmm_firmware)
endif()
# The topic table: the whole dataflow passes its checks; a broken row is refused naming it.
if(TARGET labmm_firmware)
  labmm_add_test(NAME mission_topic_table_test SOURCES mission_topic_table_test.cpp LABELS unit
                 LIBS labmm_firmware)
endif()
# The trial scorer's grasp figures (held_s needs the object between the fingers).
if(TARGET labmm_firmware)
  labmm_add_test(NAME mission_trial_scorer_test SOURCES trial_scorer_test.cpp LABELS unit
                 LIBS labmm_firmware)
endif()
