// Drawing randomised trials that are possible scenes (mission/trial_draw.hpp): the gap test
// against hand-placed books, the campaign seeds whose books were drawn into the balance (they
// failed: ejected by the solver when the fingers touched), and over --cases seeds that every
// drawn trial is clear, reproducible, and that redraws stay rare.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "labmm/drivers/sim/world/scenario.hpp"
#include "labmm/test/test_options.hpp"
#include "mission/trial_draw.hpp"

namespace ms = labmm::firmware::mission;
namespace world = labmm::drivers::sim::world;

namespace {

constexpr double kPi = std::numbers::pi;

world::Scenario with_book(double x, double y, double yaw) {
  world::Scenario s = world::default_scenario();
  s.object.x_m = x;
  s.object.y_m = y;
  s.object.yaw_rad = yaw;
  return s;
}

}  // namespace

TEST(TrialDraw, GapToTheBalanceByHand) {
  // Default book: x 0.44..0.61 (yaw -π/2, 0.17 m along x), y -0.22..0.02; balance: x 0.51..0.73,
  // y -0.48..-0.28. Moving the book's centre along y sets the gap exactly.
  EXPECT_NEAR(ms::book_instrument_gap_m(with_book(0.525, -0.10, -kPi / 2)), 0.06, 1e-9);
  EXPECT_NEAR(ms::book_instrument_gap_m(with_book(0.525, -0.19, -kPi / 2)), -0.03, 1e-9);
  // Beside the balance's front face (x < 0.51) the book may reach further along y.
  EXPECT_NEAR(ms::book_instrument_gap_m(with_book(0.40, -0.30, -kPi / 2)), 0.025, 1e-9);
  // Turned by 45°, a corner reaches 0.12·cos45° + 0.085·sin45° ≈ 0.145 m from the centre.
  const double reach = (0.12 + 0.085) * std::sqrt(0.5);
  EXPECT_NEAR(ms::book_instrument_gap_m(with_book(0.62, -0.28 + reach + 0.01, -kPi / 4)), 0.01,
              1e-9);
  // An instrument above the book's height range is no obstacle.
  world::Scenario s = with_book(0.525, -0.19, -kPi / 2);
  for (auto& b : s.instruments) b.z_m += 1.0;
  EXPECT_TRUE(std::isinf(ms::book_instrument_gap_m(s)));
}

TEST(TrialDraw, SeedsThatFailedInTheBalanceAreRedrawn) {
  // Campaign seed 1's trials 6, 17, 19, 22, 39, 46, 47 (docs/mission.md): each was lost
  // (dropped or a protective stop) with the book 21-43 mm inside the balance.
  const world::Scenario base = world::default_scenario();
  for (const std::uint64_t seed :
       {4277054828538873003ULL, 9208056383769846300ULL, 12999811736474759027ULL,
        908159537603057813ULL, 7468939089367879646ULL, 2134644531639367270ULL,
        8438124702452051208ULL}) {
    EXPECT_LT(ms::book_instrument_gap_m(world::sample_trial(base, seed)), -0.02) << seed;
    const ms::DrawnTrial d = ms::draw_possible_trial(base, seed);
    EXPECT_GE(d.redraws, 1) << seed;
    EXPECT_GE(ms::book_instrument_gap_m(d.scenario), ms::kBookInstrumentClearanceM) << seed;
  }
}

TEST(TrialDraw, EveryDrawIsPossibleAndReproducible) {
  const world::Scenario base = world::default_scenario();
  const std::uint64_t n = labmm::test::case_count(2000);
  std::uint64_t redrawn = 0;
  int most = 0;
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::uint64_t seed = labmm::test::seed() * 0x9E3779B97F4A7C15ULL + i;
    const ms::DrawnTrial d = ms::draw_possible_trial(base, seed);
    ASSERT_GE(ms::book_instrument_gap_m(d.scenario), ms::kBookInstrumentClearanceM) << seed;
    if (d.redraws == 0) {
      EXPECT_EQ(d.scenario, world::sample_trial(base, seed));  // a possible draw is kept as is
    }
    redrawn += d.redraws > 0 ? 1 : 0;
    most = std::max(most, d.redraws);
    if (i < 50) {
      EXPECT_EQ(ms::draw_possible_trial(base, seed).scenario, d.scenario);
    }
  }
  const double share = static_cast<double>(redrawn) / static_cast<double>(n);
  std::fprintf(stderr, "%llu draws: %.1f %% redrawn, at most %d redraws\n",
               static_cast<unsigned long long>(n), 100.0 * share, most);
  // About a fifth of sample_trial's draws overlap the balance; far more would mean the ranges
  // changed and the campaign measures a different scene.
  EXPECT_LT(share, 0.35);
  EXPECT_LE(most, 12);
}
