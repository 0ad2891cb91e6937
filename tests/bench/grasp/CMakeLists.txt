# bench_grasp: the NLopt selection against a dense grid search on 200 seeded object poses in the
# lab scene, and where the clearance's time goes.
labmm_add_benchmark(NAME bench_grasp SOURCES bench_grasp.cpp
  LIBS labmm_grasp labmm_collision labmm_robot NLopt::nlopt_cxx)
