# bench_sim: the simulation's real-time factor (physics + 30 Hz 640×480 RGB-D rendering with the
# default camera model, one core), and the physics-only and render-only figures.
labmm_add_benchmark(NAME bench_sim SOURCES bench_sim.cpp LIBS labmm_sim)
# bench_sim_physics: the free-motion path against every sub-step solved, side by side in one process.
labmm_add_benchmark(NAME bench_sim_physics SOURCES bench_sim_physics.cpp LIBS labmm_sim)
# bench_sensor_noise: FastSensorNoise's pass on the camera's frame, vector path beside portable.
labmm_add_benchmark(NAME bench_sensor_noise SOURCES bench_sensor_noise.cpp LIBS labmm_sim)
# bench_plane_renderer: the wrist camera's renderer alone on three views (median, frame digests).
labmm_add_benchmark(NAME bench_plane_renderer SOURCES bench_plane_renderer.cpp LIBS labmm_sim)
