# bench_grasp: the NLopt selection against a dense grid search on 200 seeded object poses.
labmm_add_benchmark(NAME bench_grasp SOURCES bench_grasp.cpp LIBS labmm_grasp labmm_robot)
