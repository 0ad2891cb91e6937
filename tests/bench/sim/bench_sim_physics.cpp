// bench_sim_physics: Bullet's cost per simulated second, the free-motion (kinematic) path against
// every sub-step solved, side by side in one process on the same motion. Both engines are driven
// directly through the ArmPlant (no drivers, no camera): the UR5e waves (bench_sim's servoj wave,
// as joint velocities) and the Hand-E opens and closes in free space above the default scene's
// book. The runs alternate in 1 s chunks so that the machine's load falls on both alike; thread
// CPU time. Usage: bench_sim_physics [--seconds S]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <vector>

#include "labmm/drivers/sim/world/bullet_physics.hpp"

namespace {

namespace sw = labmm::drivers::sim::world;

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

// One engine and where its motion is.
struct Lane {
  Lane(const sw::Scenario& s, const sw::CellGeometry& g, bool kinematic)
      : physics(s, g, {}, sw::BulletOptions{.kinematic_free_motion = kinematic}) {}
  sw::BulletPhysics physics;
  std::int64_t k = 0;
  std::vector<double> ms_per_s;

  void run_one_second() {
    labmm::drivers::sim::Joints q{};
    labmm::drivers::sim::Joints qd{};
    sw::Actuation a;
    a.grip_force_n = 60.0;
    a.finger_speed_mps = 0.1;
    const double t0 = thread_cpu_s();
    for (int i = 0; i < 1000; ++i, ++k) {
      const double t = static_cast<double>(k) * 1e-3;
      a.finger_opening_m = 0.03 + 0.02 * std::cos(0.5 * t);
      a.finger_target_m = a.finger_opening_m;
      if (k % 2 == 0) {
        labmm::drivers::sim::Joints cmd{};
        for (std::size_t j = 0; j < 6; ++j) {
          cmd[j] = 0.25 * 0.4 * std::cos(0.4 * t + static_cast<double>(j));
        }
        physics.step(cmd, 0.002, q, qd);
      }
      physics.advance(k * 1'000'000LL, 0.001, a);
    }
    ms_per_s.push_back((thread_cpu_s() - t0) * 1e3);
  }
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int seconds = 10;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--seconds") == 0) seconds = std::max(1, std::atoi(argv[i + 1]));
  }
  const sw::Scenario s;
  const sw::CellGeometry g(s);
  Lane fast(s, g, true);
  Lane solved(s, g, false);
  for (int i = 0; i < seconds; ++i) {
    fast.run_one_second();
    solved.run_one_second();
  }
  const double drift = std::abs(fast.physics.arm_q()[1] - solved.physics.arm_q()[1]);
  std::printf("free-motion path: %llu kinematic, %llu solved sub-steps; shoulder apart %.3f mrad\n",
              static_cast<unsigned long long>(fast.physics.kinematic_steps()),
              static_cast<unsigned long long>(fast.physics.dynamic_steps()), drift * 1e3);
  const double f = median(fast.ms_per_s);
  const double r = median(solved.ms_per_s);
  std::printf("RESULT sim_physics_free_ms_per_s %.2f ms\n", f);
  std::printf("RESULT sim_physics_solved_ms_per_s %.2f ms\n", r);
  std::printf("RESULT sim_physics_free_realtime_factor %.1f x\n", 1000.0 / f);
  std::printf("RESULT sim_physics_free_speedup %.1f x\n", r / f);
  return 0;
}
