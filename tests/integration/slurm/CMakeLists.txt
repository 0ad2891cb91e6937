# label slurm: `labmm campaign submit` on a real single-node Slurm (slurm-wlm and munge from
# toolchain/packages/test.txt), with the stand-in child of tests/integration/campaign. The
# script starts its own munged, slurmctld and slurmd and ends them by PID; about a minute.
if(TARGET labmm AND TARGET fake_sim_child AND NOT LABMM_SANITIZE)
  add_executable(slurm_json_tool slurm_json_tool.cpp)
  target_link_libraries(slurm_json_tool PRIVATE labmm_build nlohmann_json::nlohmann_json)
  add_test(NAME campaign_slurm_test
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/slurm_campaign_test.sh"
            $<TARGET_FILE:labmm> $<TARGET_FILE:fake_sim_child> $<TARGET_FILE:slurm_json_tool>)
  set_tests_properties(campaign_slurm_test PROPERTIES LABELS slurm TIMEOUT 300 RUN_SERIAL TRUE)
endif()
