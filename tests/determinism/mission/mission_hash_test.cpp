// The run hash (every topic message, in publication order) of the mission in the simulation:
// the same scenario and seed give the same hash in two fresh runs; another seed gives another.
// Short runs (the mission up to tracking) keep CI cheap; the whole-mission hash is compared by
// the campaign's repeated trials.
#include <gtest/gtest.h>

#include <string>

#include "mission/sim_trial.hpp"

namespace ms = labmm::firmware::mission;

namespace {

std::string hash_of(std::uint64_t seed, bool randomize, double duration_s) {
  ms::SimTrialOptions o;
  o.seed = seed;
  o.seed_given = true;
  o.randomize = randomize;
  o.duration_s = duration_s;
  bool bad = false;
  return ms::run_sim_trial(o, bad, nullptr)["hash"].get<std::string>();
}

}  // namespace

TEST(MissionHash, SameSeedSameHashOtherSeedOtherHash) {
  const std::string a = hash_of(7, true, 4.0);
  const std::string b = hash_of(7, true, 4.0);
  const std::string c = hash_of(8, true, 4.0);
  EXPECT_EQ(a.size(), 16U);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}
