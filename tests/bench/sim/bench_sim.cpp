// bench_sim: how much faster than real time the simulated cell runs on one core.
//   physics-only   SimCell's devices + physics, no camera
//   render-only    the wrist camera's frames (renderer + noise and depth models), per frame
//   camera         one frame as the wrist camera makes it (renderer, gain in the noise pass, noise)
//   full           devices + physics + 30 Hz 640×480 RGB-D frames = sim_realtime_factor
// The arm moves (a servoj wave through the real UrDriver) and the base drives (CAN), so the world
// has work to do; the drivers' own time is excluded (only the clock's sleeps, which step the
// world, are timed). Every frame is read (try_next), so every frame is rendered. Two motions, each
// for physics-only and full, so that both of Bullet's paths are measured:
//   clear     the base drives back from the table and returns while the arm waves: nothing
//             touches, as in the mission's drive and reach (sim_realtime_factor)
//   contact   the base sweeps the waving arm into the table's instruments, as this bench did
//             before: the solver runs in ~45 % of the sub-steps (…_contact). The mission's grasp,
//             lift and hold (fingers on the book: ~4 s of its 18 s) solve every sub-step.
// Usage: bench_sim [--seconds S] [--engine kinematic|bullet] [--physics-only]
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "labmm/core/vision/rgbd_renderer.hpp"
#include "labmm/drivers/can_wheels/base_controller.hpp"
#include "labmm/drivers/sim/world/bullet_physics.hpp"
#include "labmm/drivers/sim/world/fast_plane_renderer.hpp"
#include "labmm/drivers/sim/world/fast_sensor_noise.hpp"
#include "labmm/drivers/sim/world/sim_cell.hpp"
#include "labmm/drivers/sim/world/wrist_camera.hpp"
#include "labmm/drivers/ur/ur_driver.hpp"

namespace {

// Thread CPU time: the machine is shared (other builds run beside), and the figure is "on one
// core", so the time this thread ran is what counts, not the wall time it waited.
struct Clock {
  using duration = std::chrono::nanoseconds;
  using time_point = std::chrono::time_point<Clock, duration>;
  static time_point now() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return time_point(duration(ts.tv_sec * 1'000'000'000LL + ts.tv_nsec));
  }
};
namespace sw = labmm::drivers::sim::world;

// What one Clock::now() adds to an interval it bounds: on this VM a thread-CPU clock read is a
// system call (~1.3 µs; the vDSO serves only the wall clocks), and the world step it brackets
// every 2 ms costs a few µs in free motion, so the reads would be ~20 % of the physics-only
// figure. Measured here, in this process (the median of 15 rounds of 2000 back-to-back reads),
// and subtracted from each timed step: an interval holds one read's worth (the end of the first,
// the start of the second).
double clock_read_s() {
  std::vector<double> per_read;
  for (int round = 0; round < 15; ++round) {
    constexpr int kReads = 2000;
    const auto t0 = Clock::now();
    for (int i = 0; i < kReads; ++i) {
      (void)Clock::now();
    }
    const auto t1 = Clock::now();
    per_read.push_back(std::chrono::duration<double>(t1 - t0).count() / (kReads + 1));
  }
  std::sort(per_read.begin(), per_read.end());
  return per_read[per_read.size() / 2];
}

struct RunFigures {
  double sim_s = 0.0;
  double world_wall_s = 0.0;
  std::uint64_t frames = 0;
  std::int64_t timed_steps = 0;  // intervals timed (each bounded by two clock reads)
  double solved_fraction = 0.0;  // of Bullet's sub-steps: contact or limit, the solver ran
};

// How the base drives while the arm waves.
enum class Motion {
  kClear,    // the mission's kind of motion: nothing touches (the free-motion path)
  kContact,  // the arm swept into the instruments: Bullet solves contact in many sub-steps
};

RunFigures run(const sw::Scenario& s, double seconds, bool camera, Motion motion,
               double clock_read) {
  sw::SimCell cell(s, 7);
  cell.set_camera_enabled(camera);
  labmm::drivers::ur::UrDriver ur({}, cell.ur_driver_streams());
  labmm::drivers::can_wheels::BaseController base(cell.base_can(), cell.base_config());
  base.start(0);
  RunFigures f;
  const std::int64_t frame_ns = 2'000'000;
  const auto frames = static_cast<std::int64_t>(seconds / 0.002);
  std::array<double, 6> q0{};
  bool have_q0 = false;
  for (std::int64_t k = 0; k < frames; ++k) {
    const std::int64_t now = cell.clock().now_ns();
    ur.step(now);
    if (ur.phase() == labmm::drivers::ur::UrDriverPhase::kControlling) {
      if (!have_q0) {
        q0 = ur.state().q_rad;
        have_q0 = true;
      }
      labmm::core::runtime::ArmSetpointMsg sp;
      sp.stamp_ns = now;
      sp.mode = labmm::core::runtime::ArmControlMode::kServoj;
      sp.resume_count = ur.state().resume_count;
      const double t = static_cast<double>(now) * 1e-9;
      for (std::size_t i = 0; i < 6; ++i) {
        sp.q_rad[i] = q0[i] + 0.25 * std::sin(0.4 * t + static_cast<double>(i)) -
                      0.25 * std::sin(static_cast<double>(i));
      }
      ur.set_setpoint(sp);
    }
    if (k % 10 == 0) {
      const double tb = static_cast<double>(now) * 1e-9;
      if (motion == Motion::kClear) {
        // Back from the table and forth to the start, sideways and turning a little either way
        // (x ≤ 0: the arm never reaches over the table top further than at the start).
        base.set_command({now, -0.1 * std::sin(0.3 * tb), 0.05 * std::sin(0.2 * tb),
                          0.05 * std::sin(0.25 * tb)});
      } else {
        // Sideways and turning one way: from ~7 s the base sweeps the arm into the table's
        // instruments (≈ 45 % of the sub-steps then solve contact), as this bench did before.
        base.set_command({now, 0.1 * std::sin(0.3 * tb), 0.05, 0.05});
      }
      base.step(now);
    }
    const auto t0 = Clock::now();
    cell.clock().sleep_until_ns(now + frame_ns);
    // Every frame is read (the camera renders on demand: an unread frame would cost nothing).
    labmm::core::runtime::RgbdFrame image;
    (void)cell.camera().try_next(image);
    f.world_wall_s += std::chrono::duration<double>(Clock::now() - t0).count();
    ++f.timed_steps;
  }
  f.world_wall_s -= clock_read * static_cast<double>(f.timed_steps);
  f.sim_s = static_cast<double>(cell.clock().now_ns()) * 1e-9;
  f.frames = cell.camera_renders();
  if (const auto* b = dynamic_cast<const sw::BulletPhysics*>(&cell.physics())) {
    const auto all = static_cast<double>(b->kinematic_steps() + b->dynamic_steps());
    f.solved_fraction = all > 0.0 ? static_cast<double>(b->dynamic_steps()) / all : 0.0;
  }
  return f;
}

// The standard normal's quantiles at (i + 0.5) / 4096, the serial generator's table (built once).
const std::array<float, 4096>& normal_quantiles() {
  static const std::array<float, 4096> kTable = [] {
    std::array<float, 4096> t{};
    for (std::size_t i = 0; i < t.size(); ++i) {
      // Φ(x) = p by bisection on erfc (monotone); 60 halvings reach double precision.
      const double p = (static_cast<double>(i) + 0.5) / 4096.0;
      double lo = -10.0;
      double hi = 10.0;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        const double cdf = 0.5 * std::erfc(-mid / std::sqrt(2.0));
        (cdf < p ? lo : hi) = mid;
      }
      t[i] = static_cast<float>(0.5 * (lo + hi));
    }
    return t;
  }();
  return kTable;
}

// The camera's sensor pass before the counter-based generator, for the side-by-side figure: the
// renderer's three float passes for gain and vignetting, then a serial SplitMix64 generator (a
// 4096-entry quantile table, five 12-bit draws per 64-bit word). Same models, same work.
class SerialNoise {
 public:
  explicit SerialNoise(const sw::NoiseLevels& n) : n_(n) {
    for (std::size_t v = 0; v < sigma_.size(); ++v) {
      sigma_[v] = static_cast<float>(std::sqrt(n.read_noise_dn * n.read_noise_dn +
                                               n.shot_noise_gain * static_cast<double>(v)));
    }
  }
  void apply(labmm::core::vision::RenderedFrame& f, std::uint64_t seed) {
    const int w = f.colour.cols;
    const int h = f.colour.rows;
    if (vignette_.empty()) {
      vignette_.create(h, w, CV_32FC3);
      const double cx = (w - 1) * 0.5;
      const double cy = (h - 1) * 0.5;
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          const double r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (cx * cx + cy * cy);
          const auto v = static_cast<float>((1.0 - n_.vignetting * r2) * n_.gain);
          vignette_.at<cv::Vec3f>(y, x) = {v, v, v};
        }
      }
    }
    f.colour.convertTo(scratch_, CV_32FC3);
    cv::multiply(scratch_, vignette_, scratch_);
    scratch_.convertTo(f.colour, CV_8UC3, 1.0, n_.bias);
    state_ = seed;
    left_ = 0;
    for (int y = 0; y < h; ++y) {
      auto* row = f.colour.ptr<std::uint8_t>(y);
      for (int i = 0; i < w * 3; ++i) {
        const float v = static_cast<float>(row[i]) + sigma_[row[i]] * normal();
        row[i] = static_cast<std::uint8_t>(std::clamp(v, 0.0F, 255.0F) + 0.5F);
      }
    }
    state_ = seed ^ 0xA5A5A5A5ULL;
    left_ = 0;
    const double k = n_.depth_subpixel / (n_.depth_focal_px * n_.depth_baseline_m);
    for (int y = 0; y < h; ++y) {
      const auto* zr = f.depth_true_m.ptr<float>(y);
      auto* out = f.depth_mm.ptr<std::uint16_t>(y);
      for (int x = 0; x < w; ++x) {
        if (out[x] == 0) {
          continue;
        }
        double z = static_cast<double>(zr[x]) * (1.0 + n_.depth_scale_bias);
        z += z * z * k * static_cast<double>(normal());
        const bool dropped = static_cast<double>(next() >> 40U) * 0x1.0p-24 < n_.depth_dropout;
        out[x] = (dropped || !(z > 0.1) || z > 10.0) ? std::uint16_t{0}
                                                     : static_cast<std::uint16_t>(z * 1000.0 + 0.5);
      }
    }
  }

 private:
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  }
  float normal() {
    if (left_ == 0) {
      word_ = next();
      left_ = 5;
    }
    const auto i = static_cast<std::size_t>(word_ & 0xFFFU);
    word_ >>= 12U;
    --left_;
    return normal_quantiles()[i];
  }
  sw::NoiseLevels n_;
  std::array<float, 256> sigma_{};
  cv::Mat vignette_;
  cv::Mat scratch_;
  std::uint64_t state_ = 0;
  std::uint64_t word_ = 0;
  int left_ = 0;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 16.0;          // one period of the arm's wave
  std::string engine = "bullet";  // the default scene's engine
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--seconds") == 0) seconds = std::atof(argv[i + 1]);
    if (std::strcmp(argv[i], "--engine") == 0) engine = argv[i + 1];
  }
  const bool physics_only = argc > 1 && std::strcmp(argv[argc - 1], "--physics-only") == 0;
  cv::setNumThreads(1);  // one core: OpenCV's resize/blur would otherwise fan out
  sw::Scenario s;
  s.physics.engine =
      engine == "bullet" ? sw::PhysicsEngine::kBullet : sw::PhysicsEngine::kKinematic;

  const double clock_read = clock_read_s();
  const RunFigures physics = run(s, seconds, false, Motion::kClear, clock_read);
  const RunFigures physics_contact = run(s, seconds, false, Motion::kContact, clock_read);
  const auto print_physics = [&] {
    std::printf("RESULT sim_clock_read_us %.2f us\n", clock_read * 1e6);
    std::printf("RESULT sim_physics_realtime_factor %.1f x\n",
                physics.sim_s / physics.world_wall_s);
    std::printf("RESULT sim_physics_solved_steps %.1f %%\n", 100.0 * physics.solved_fraction);
    std::printf("RESULT sim_physics_realtime_factor_contact %.1f x\n",
                physics_contact.sim_s / physics_contact.world_wall_s);
    std::printf("RESULT sim_physics_solved_steps_contact %.1f %%\n",
                100.0 * physics_contact.solved_fraction);
  };
  if (physics_only) {
    print_physics();
    return 0;
  }
  const RunFigures full = run(s, seconds, true, Motion::kClear, clock_read);
  const RunFigures full_contact = run(s, seconds, true, Motion::kContact, clock_read);

  // Render-only: the camera's frames from the start pose, one at a time.
  std::vector<double> frame_ms;
  // The renderer alone on the last view, side by side with core/vision's RgbdRenderer (the
  // camera's renderer before FastPlaneRenderer), interleaved so the machine's load hits both.
  std::vector<double> fast_ms;
  std::vector<double> reference_ms;
  // The sensor pass (gain, vignetting, bias, colour and depth noise) on the same frame, side by
  // side with the serial generator it replaced.
  std::vector<double> noise_ms;
  std::vector<double> serial_noise_ms;
  double camera_ms_p50 = 0.0;
  {
    sw::SimCell cell(s, 7);
    for (int i = 0; i < 60; ++i) {
      const auto t0 = Clock::now();
      cell.step_to(cell.world_ns() + 33'000'000);  // one frame (+ 33 physics sub-steps)
      labmm::core::runtime::RgbdFrame image;
      (void)cell.camera().try_next(image);
      frame_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    const labmm::core::vision::RenderScene& view = cell.synthetic_camera().view();
    sw::FastPlaneRenderer fast;
    labmm::core::vision::RgbdRenderer reference;
    labmm::core::vision::RenderedFrame out;
    for (int i = 0; i < 31; ++i) {
      auto t0 = Clock::now();
      fast.render(view, out);
      fast_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      t0 = Clock::now();
      reference.render(view, out);
      reference_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    const sw::NoiseLevels n = sw::WristCamera::noise_levels(s.camera);
    sw::FastSensorNoise counter(n);
    sw::FastSensorNoise counter_for_camera(n);
    SerialNoise serial(n);
    fast.set_gain_in_post_process(true);
    // The camera's frame as the wrist camera makes it: the renderer with gain, vignetting and
    // bias left to the noise pass, then the noise pass (the figure the 20x needs at <= 1.5 ms).
    std::vector<double> camera_ms;
    for (int i = 0; i < 31; ++i) {
      const auto t0 = Clock::now();
      fast.render(view, out);
      counter_for_camera.apply(out, static_cast<std::uint64_t>(i));
      camera_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    camera_ms_p50 = median(camera_ms);
    fast.render(view, out);
    const labmm::core::vision::RenderedFrame clean = out;
    labmm::core::vision::RenderedFrame work;
    for (int i = 0; i < 31; ++i) {
      clean.colour.copyTo(work.colour);
      clean.depth_mm.copyTo(work.depth_mm);
      work.depth_true_m = clean.depth_true_m;
      auto t0 = Clock::now();
      counter.apply(work, static_cast<std::uint64_t>(i));
      noise_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      clean.colour.copyTo(work.colour);
      clean.depth_mm.copyTo(work.depth_mm);
      t0 = Clock::now();
      serial.apply(work, static_cast<std::uint64_t>(i));
      serial_noise_ms.push_back(
          std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
  }
  const double full_rtf = full.sim_s / full.world_wall_s;
  const double render_ms =
      median(frame_ms) - 33.0 * 1e3 * physics.world_wall_s / (physics.sim_s * 1e3);
  std::fprintf(stderr, "engine %s, %.1f s simulated, %llu frames\n", engine.c_str(), full.sim_s,
               static_cast<unsigned long long>(full.frames));
  print_physics();
  std::printf("RESULT sim_render_ms_per_frame_p50 %.2f ms\n", render_ms);
  std::printf("RESULT sim_render_only_realtime_factor %.1f x\n", 1000.0 / (30.0 * render_ms));
  std::printf("RESULT sim_reference_renderer_ms_p50 %.2f ms\n", median(reference_ms));
  std::printf("RESULT sim_fast_renderer_ms_p50 %.2f ms\n", median(fast_ms));
  std::printf("RESULT sim_fast_renderer_speedup %.1f x\n", median(reference_ms) / median(fast_ms));
  std::printf("RESULT sim_serial_noise_ms_p50 %.2f ms\n", median(serial_noise_ms));
  std::printf("RESULT sim_noise_ms_p50 %.2f ms\n", median(noise_ms));
  std::printf("RESULT sim_noise_speedup %.1f x\n", median(serial_noise_ms) / median(noise_ms));
  std::printf("RESULT sim_camera_frame_ms_p50 %.2f ms\n", camera_ms_p50);
  std::printf("RESULT sim_realtime_factor_contact %.1f x\n",
              full_contact.sim_s / full_contact.world_wall_s);
  std::printf("RESULT sim_realtime_factor %.1f x\n", full_rtf);
  return 0;
}
