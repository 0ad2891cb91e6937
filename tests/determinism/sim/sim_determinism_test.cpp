// World determinism: the same scenario and seed give a bit-identical state_hash() trajectory
// (every 100 ms of a run that drives the arm, the base and the gripper through the real drivers),
// in this process, after another cell, and in a separate process; another seed gives another.
#include <gtest/gtest.h>

#include <unistd.h>
#include <array>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cell_rig.hpp"
#include "labmm/test/test_options.hpp"

namespace {

namespace sw = labmm::drivers::sim::world;

sw::PhysicsEngine engine_from_env() {
  const char* e = std::getenv("LABMM_SIM_ENGINE");
  return e != nullptr && std::string(e) == "bullet" ? sw::PhysicsEngine::kBullet
                                                    : sw::PhysicsEngine::kKinematic;
}

// A trial drawn from the default scenario, run for `seconds` with motion on every device.
std::vector<std::uint64_t> trajectory(std::uint64_t seed, double seconds,
                                      sw::PhysicsEngine engine) {
  sw::Scenario s = sw::sample_trial(sw::Scenario{}, seed);
  s.physics.engine = engine;
  labmm::test::CellRig rig(s, seed);
  rig.base.start(0);
  rig.gripper.activate();
  std::vector<std::uint64_t> out;
  std::array<double, 6> q0 = s.robot.arm_q_rad;
  const int frames = static_cast<int>(seconds / 0.002);
  for (int k = 0; k < frames; ++k) {
    const std::int64_t now = rig.cell.clock().now_ns();
    if (rig.ur.phase() == labmm::drivers::ur::UrDriverPhase::kControlling) {
      labmm::core::runtime::ArmSetpointMsg sp;
      sp.stamp_ns = now;
      sp.mode = labmm::core::runtime::ArmControlMode::kServoj;
      sp.resume_count = rig.ur.state().resume_count;
      const double t = static_cast<double>(now) * 1e-9;
      for (std::size_t i = 0; i < 6; ++i) {
        sp.q_rad[i] = q0[i] + 0.2 * std::sin(0.7 * t + static_cast<double>(i)) -
                      0.2 * std::sin(static_cast<double>(i));
      }
      rig.ur.set_setpoint(sp);
    }
    if (k % 10 == 0) {
      rig.base.set_command({now, 0.1, 0.05 * std::sin(static_cast<double>(now) * 1e-9), 0.1});
    }
    if (k == 1000) {
      rig.gripper.close(0.05, 60.0);
    }
    rig.frame();
    if (k % 50 == 49) {
      out.push_back(rig.cell.state_hash());
    }
  }
  return out;
}

std::uint64_t digest(const std::vector<std::uint64_t>& t) {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  for (std::uint64_t v : t) {
    h = (h ^ v) * 0x100000001B3ULL;
  }
  return h;
}

constexpr double kSeconds = 2.5;

TEST(SimDeterminism, SameSeedSameTrajectoryAnotherSeedAnother) {
  const auto engine = engine_from_env();
  const auto a = trajectory(7, kSeconds, engine);
  const auto b = trajectory(8, kSeconds, engine);
  const auto a2 = trajectory(7, kSeconds, engine);  // a fresh cell after another one
  ASSERT_EQ(a.size(), a2.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i], a2[i]) << "sample " << i;
  }
  EXPECT_NE(digest(a), digest(b));
  // Every sample differs between the seeds (the camera's noise alone sees to that).
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NE(a[i], b[i]) << "sample " << i;
  }
}

// The child half of the cross-process check: prints the digest and nothing else matters.
// Disabled, so that only AcrossProcesses runs it (a skip in every normal run would mark the
// binary as skipped).
TEST(SimDeterminism, DISABLED_ChildPrintsDigest) {
  std::printf("DIGEST %016" PRIx64 "\n", digest(trajectory(7, kSeconds, engine_from_env())));
}

TEST(SimDeterminism, AcrossProcesses) {
  const std::uint64_t here = digest(trajectory(7, kSeconds, engine_from_env()));
  // This binary's own path (popen's shell would read its own /proc/self/exe).
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  ASSERT_GT(n, 0);
  exe[n] = '\0';
  const std::string cmd =
      std::string("'") + exe +
      "' --gtest_also_run_disabled_tests --gtest_filter=SimDeterminism.DISABLED_ChildPrintsDigest";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char line[256];
  std::string child;
  while (std::fgets(line, sizeof line, p) != nullptr) {
    const std::string l(line);
    if (l.rfind("DIGEST ", 0) == 0) child = l.substr(7, 16);
  }
  EXPECT_EQ(pclose(p), 0);
  char want[17];
  std::snprintf(want, sizeof want, "%016" PRIx64, here);
  EXPECT_EQ(child, std::string(want));
}

}  // namespace
