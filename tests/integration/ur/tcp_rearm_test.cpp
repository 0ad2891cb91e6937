// Over loopback TCP: the driver stalls, the emulated script halts with stopj on its read
// timeout, and the driver re-arms once it runs again.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "tcp_rig.hpp"

namespace {

TEST(UrTcp, StallHaltsTheScriptAndTheDriverRearms) {
  labmm::test::TcpRig rig(2500);
  rig.start();
  auto run_until = [&](auto pred, int frames) {
    for (int k = 0; k < frames; ++k) {
      rig.driver->step(rig.wait_driver_slot());
      if (pred()) {
        return true;
      }
    }
    return false;
  };
  ASSERT_TRUE(run_until([&] { return rig.driver->state().control_connected; }, 2500));
  const auto resumes = rig.driver->state().resume_count;
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // > the 20 ms read timeout
  ASSERT_TRUE(run_until([&] { return !rig.driver->state().control_connected; }, 100));
  ASSERT_TRUE(run_until([&] { return rig.driver->state().control_connected; }, 2500))
      << "did not re-arm";
  EXPECT_EQ(rig.driver->state().resume_count, resumes + 1);
  rig.stop();
  EXPECT_GE(rig.emulator->runner().timeouts(), 1U);
}

}  // namespace
