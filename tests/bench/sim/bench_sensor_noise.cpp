// bench_sensor_noise: FastSensorNoise on the wrist camera's frame (bench_sim's view, rendered
// with gain in the noise pass, the default camera model), the whole pass and its colour part,
// the best path side by side with the AVX2 and portable paths (same bytes), interleaved so the
// machine's load hits all alike. Thread CPU time, medians. Usage: bench_sensor_noise [--runs N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <vector>

#include <opencv2/core.hpp>

#include "labmm/drivers/sim/world/fast_plane_renderer.hpp"
#include "labmm/drivers/sim/world/fast_sensor_noise.hpp"
#include "labmm/drivers/sim/world/sim_cell.hpp"
#include "labmm/drivers/sim/world/wrist_camera.hpp"

namespace {

namespace sw = labmm::drivers::sim::world;
namespace v = labmm::core::vision;

double thread_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// One pass on a fresh copy of the clean frame (the copy is not timed).
double timed_pass(sw::FastSensorNoise& noise, const v::RenderedFrame& clean, v::RenderedFrame& work,
                  std::uint64_t seed) {
  clean.colour.copyTo(work.colour);
  clean.depth_mm.copyTo(work.depth_mm);
  work.depth_true_m = clean.depth_true_m;
  const double t0 = thread_ms();
  noise.apply(work, seed);
  return thread_ms() - t0;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 101;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--runs") == 0) runs = std::max(1, std::atoi(argv[i + 1]));
  }
  cv::setNumThreads(1);
  const sw::Scenario s;
  sw::SimCell cell(s, 7);
  cell.step_to(cell.world_ns() + 33'000'000);
  sw::FastPlaneRenderer renderer;
  renderer.set_gain_in_post_process(true);
  v::RenderedFrame clean;
  renderer.render(cell.synthetic_camera().view(), clean);

  const sw::NoiseLevels n = sw::WristCamera::noise_levels(s.camera);
  sw::NoiseLevels colour_only = n;
  colour_only.depth_noise = false;
  colour_only.depth_dropout = 0.0;

  sw::FastSensorNoise full(n);
  sw::FastSensorNoise colour(colour_only);
  sw::FastSensorNoise avx2(n);
  avx2.set_path(sw::FastSensorNoise::Path::kAvx2);
  sw::FastSensorNoise portable(n);
  portable.set_path(sw::FastSensorNoise::Path::kPortable);
  v::RenderedFrame work;
  std::vector<double> full_ms;
  std::vector<double> colour_ms;
  std::vector<double> avx2_ms;
  std::vector<double> portable_ms;
  for (int i = 0; i < runs; ++i) {
    const auto seed = static_cast<std::uint64_t>(i);
    full_ms.push_back(timed_pass(full, clean, work, seed));
    colour_ms.push_back(timed_pass(colour, clean, work, seed));
    avx2_ms.push_back(timed_pass(avx2, clean, work, seed));
    portable_ms.push_back(timed_pass(portable, clean, work, seed));
  }
  std::fprintf(stderr, "%dx%d frame, %d runs, vector path %s\n", clean.colour.cols,
               clean.colour.rows, runs,
               sw::FastSensorNoise::best_path() == sw::FastSensorNoise::Path::kAvx512 ? "AVX-512"
               : sw::FastSensorNoise::best_path() == sw::FastSensorNoise::Path::kAvx2 ? "AVX2"
                                                                                      : "portable");
  std::printf("RESULT sensor_noise_ms_p50 %.3f ms\n", median(full_ms));
  std::printf("RESULT sensor_noise_colour_ms_p50 %.3f ms\n", median(colour_ms));
  std::printf("RESULT sensor_noise_depth_ms_p50 %.3f ms\n", median(full_ms) - median(colour_ms));
  std::printf("RESULT sensor_noise_avx2_ms_p50 %.3f ms\n", median(avx2_ms));
  std::printf("RESULT sensor_noise_portable_ms_p50 %.3f ms\n", median(portable_ms));
  std::printf("RESULT sensor_noise_vector_speedup %.1f x\n", median(portable_ms) / median(full_ms));
  return 0;
}
