labmm_add_benchmark(NAME bench_kinematics SOURCES bench_kinematics.cpp LIBS labmm_robot orocos-kdl)
