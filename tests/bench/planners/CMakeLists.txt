# bench_planning: labmm's RRT-Connect and RRT* side by side with OMPL 1.5 on the same scene, the
# same collision checker and the same 50 seeded queries. Without OMPL it measures labmm alone.
labmm_add_benchmark(NAME bench_planning SOURCES bench_planning.cpp planning_queries.cpp
  LIBS labmm_motion)
if(TARGET bench_planning AND LABMM_HAVE_OMPL)
  target_compile_definitions(bench_planning PRIVATE LABMM_HAVE_OMPL=1)
  target_include_directories(bench_planning SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(bench_planning PRIVATE ${OMPL_LIBRARIES})
  add_dependencies(labmm_peer_benchmarks bench_planning)
endif()
