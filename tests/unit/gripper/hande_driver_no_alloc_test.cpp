// The driver's cyclic path (step, commands) allocates nothing after construction: counted with a
// replaced global operator new over a whole activate / close / open scenario.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "labmm/drivers/gripper/hande_driver.hpp"
#include "labmm/drivers/sim/hande/hande_rtu_slave.hpp"
#include "labmm/drivers/sim/hande/sim_register_port.hpp"
#include "labmm/drivers/sim/hande/simulated_hande.hpp"
#include "labmm/test/counting_allocator.hpp"

namespace g = labmm::drivers::gripper;
namespace sim = labmm::drivers::sim;

TEST(HandeDriverNoAlloc, StepAndCommandsDoNotAllocate) {
  sim::SimulatedHandeConfig sc;
  sc.activation_duration_ns = 50'000'000;
  sim::SimulatedHande hande(sc);
  hande.set_object_width_m(0.02);
  sim::HandeRtuSlave slave(hande, 9);
  sim::SimRegisterPort port(slave);
  g::HandeConfig cfg;
  cfg.poll_period_ns = 5'000'000;
  g::HandeDriver driver(port, cfg);

  const auto before = labmm::test::allocation_count();
  std::int64_t t = 0;
  driver.activate();
  for (int i = 0; i < 3000; ++i) {
    if (i == 500) driver.close(0.1, 60);
    if (i == 2000) driver.open(0.1, 60);
    t += 1'000'000;
    driver.step(t);
  }
  const auto after = labmm::test::allocation_count();
  EXPECT_EQ(after - before, 0);
  EXPECT_GT(driver.status().exchanges_ok, 100U);  // it did work
  EXPECT_TRUE(driver.status().activated);
}
