# bench_perception: the synthetic RGB-D benchmark of issue 4 (labmm's default pipeline, the
# source's SIFT + FLANN + 3-point method, and ViSP's planar RGB-D pose as a pose peer).
set(_sources bench_perception.cpp)
if(LABMM_HAVE_VISP)
  list(APPEND _sources visp_peer.cpp)
  # ViSP 3.5's headers are C++17 only (template-id constructors are ill-formed in C++20), so
  # the one file that includes them is compiled as C++17; its header exposes no ViSP type.
  set_source_files_properties(visp_peer.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
endif()
labmm_add_benchmark(NAME bench_perception SOURCES ${_sources} LIBS labmm_vision)
if(TARGET bench_perception AND LABMM_HAVE_VISP)
  target_compile_definitions(bench_perception PRIVATE LABMM_HAVE_VISP=1)
  target_include_directories(bench_perception SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})
  target_link_libraries(bench_perception PRIVATE ${VISP_LIBRARIES})
  add_dependencies(labmm_peer_benchmarks bench_perception)
endif()

# bench_redetect: one re-detection, configuration against configuration, on the same frames.
labmm_add_benchmark(NAME bench_redetect SOURCES bench_redetect.cpp LIBS labmm_vision)

# bench_tracker: the tracked-frame pose update, configuration against configuration.
labmm_add_benchmark(NAME bench_tracker SOURCES bench_tracker.cpp LIBS labmm_vision)
