#pragma once
// Helpers shared by the perception benchmarks: percentiles, the detection-correctness rule
// (worst corner within max(4 px, 4 % of the diagonal) of the truth) and the two clocks every
// latency is measured with. Thread CPU time is the figure that survives a shared machine: it
// leaves out the time the thread waited for a core, which wall time on 2 cores loaded by other
// builds inflates 2–3×; wall time is what an idle core would show.
#include <malloc.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include "labmm/core/vision/benchmark_assets.hpp"
#include "labmm/core/vision/detection.hpp"
#include "labmm/core/vision/planar_template.hpp"
#include "labmm/core/vision/quad_gate.hpp"
#include "labmm/core/vision/scene_sampler.hpp"

namespace labmm::bench {

// The process as the perception task runs: one core (no OpenCV worker pool), and large buffers
// kept in the heap between frames (glibc's dynamic mmap threshold otherwise makes every frame pay
// for fresh pages). labmm's main() sets the same thresholds.
inline void run_like_the_perception_task() {
  cv::setNumThreads(1);
  mallopt(M_MMAP_THRESHOLD, 64 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 256 * 1024 * 1024);
}

// The benchmark scenes' images into `assets`; false (with the missing file named on stderr,
// under the benchmark's name) when opencv-doc is not installed.
inline bool load_assets(const char* bench, core::vision::BenchmarkAssets& assets) {
  assets = core::vision::load_benchmark_assets();
  if (assets.ok()) return true;
  std::fprintf(stderr, "%s: cannot read opencv-doc image %s (install opencv-doc)\n", bench,
               assets.missing.c_str());
  return false;
}

inline double percentile(std::vector<double> v, double p) {
  if (v.empty()) {
    return std::nan("");
  }
  std::sort(v.begin(), v.end());
  const double idx = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(idx));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (idx - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

inline double mean(const std::vector<double>& v) {
  if (v.empty()) {
    return std::nan("");
  }
  double s = 0.0;
  for (const double x : v) {
    s += x;
  }
  return s / static_cast<double>(v.size());
}

inline double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

// Wall and thread-CPU milliseconds of one call, measured together.
struct Stopwatch {
  std::chrono::steady_clock::time_point wall0 = std::chrono::steady_clock::now();
  double cpu0 = thread_cpu_ms();
  double wall_ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall0)
        .count();
  }
  double cpu_ms() const { return thread_cpu_ms() - cpu0; }
};

inline bool detection_correct(const core::vision::Detection& d,
                              const core::vision::SceneTruth& truth,
                              const core::vision::PlanarTemplate& tpl) {
  if (!d.detected || !truth.present || d.template_index != truth.object_index) {
    return false;
  }
  std::array<cv::Point2d, 4> gt{};
  if (!core::vision::project_corners(truth.h, tpl.width_px(), tpl.height_px(), gt)) {
    return false;
  }
  const double diag = cv::norm(gt[0] - gt[2]);
  return core::vision::worst_corner_distance(d.corners, gt) <= std::max(4.0, 0.04 * diag);
}

}  // namespace labmm::bench
