#pragma once
// Drawing a randomised trial that is a possible scene. sample_trial (drivers/sim/world) draws the
// book's rest pose from independent ranges, and some draws put a corner of the book 2-4 cm
// inside the balance that stands behind it: two solids in one place. Bullet keeps the scripted
// (kinematic) book there until the fingers touch it; then the book becomes dynamic and the
// solver ejects it at 1-3 m/s out of the fingers (a "drop" in the lift, or a protective stop as
// it strikes the hand). A campaign of 48 trials (seed 1) lost exactly the 7 trials whose book
// overlapped the balance by 21-43 mm, and no other (docs/mission.md).
//
// Such a draw is not a trial of the mission, so it is redrawn: attempt k > 0 samples with seed
// splitmix64(seed + k) until the book rests clear of every instrument. A rejection keeps the
// distribution of the trials that were possible (uniform over the feasible part of the ranges),
// where shifting the book would pile trials up against the balance. Pure: the same seed always
// gives the same trial, so `labmm sim --randomize --seed T` still reproduces campaign trial T.
#include <cstdint>

#include "labmm/drivers/sim/world/scenario.hpp"

namespace labmm::firmware::mission {

// Clearance the book's rest footprint keeps from an instrument standing on the table (Bullet's
// contact margins make touching boxes push each other a little).
inline constexpr double kBookInstrumentClearanceM = 0.002;
inline constexpr int kMaxTrialRedraws = 64;

// The gap between the book at its rest pose and the nearest instrument whose height range meets
// the book's (negative: they overlap by that much, along the axis of least overlap).
double book_instrument_gap_m(const drivers::sim::world::Scenario& scenario);

struct DrawnTrial {
  drivers::sim::world::Scenario scenario;
  int redraws = 0;  // 0: sample_trial(base, seed) itself was possible
};

// One randomised trial in kAbsentTrialPeriod has no book at the workstation (the campaign's
// precision needs frames where there is nothing to find: in a normal trial the book is in view
// from the first frame to the approach). A pure function of the trial seed, independent of
// sample_trial's draws, so a shard or `labmm sim --randomize --seed T` agree on it.
inline constexpr std::uint64_t kAbsentTrialPeriod = 10;
bool object_absent_trial(std::uint64_t seed);
// Where an absent trial's book is: this far beyond its drawn rest pose along the world x, past
// the table's far end, below every view the arm can take (the camera looks down ≥ 34°).
inline constexpr double kAbsentShiftM = 3.0;

// sample_trial(base, seed), redrawn while the book would rest inside an instrument. Throws
// std::runtime_error after kMaxTrialRedraws (the ranges leave no room: a scenario error).
DrawnTrial draw_possible_trial(const drivers::sim::world::Scenario& base, std::uint64_t seed);

}  // namespace labmm::firmware::mission
