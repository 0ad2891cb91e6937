# The mission end to end on a cell of main's simulated devices (virtual time).
if(TARGET labmm_firmware AND TARGET labmm_linux)
  labmm_add_test(NAME mission_cell_test SOURCES mission_cell_test.cpp LABELS integration
                 LIBS labmm_firmware labmm_linux TIMEOUT 300)
endif()
