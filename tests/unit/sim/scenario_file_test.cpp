// Scenario files: the default file is the embedded default; unknown keys, wrong types and values
// out of range are ConfigErrors that name the key path; sample_trial is a pure function of
// (scenario, seed) and stays inside the randomisation ranges.
#include <gtest/gtest.h>

#include <string>

#include "config/scenario_file.hpp"
#include "labmm/drivers/sim/world/scenario.hpp"
#include "labmm/test/test_options.hpp"

namespace {

using labmm::drivers::sim::world::Scenario;
using labmm::firmware::config::ConfigError;
using labmm::firmware::config::load_scenario;
using labmm::firmware::config::parse_scenario_yaml;

std::string error_of(const std::string& yaml) {
  try {
    parse_scenario_yaml(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ScenarioFile, DefaultFileLoadsToTheEmbeddedDefault) {
  const Scenario s = load_scenario(std::string(LABMM_SOURCE_DIR) + "/docs/scenarios/default.yaml");
  EXPECT_TRUE(s == labmm::drivers::sim::world::default_scenario());
  EXPECT_TRUE(s == Scenario{});
}

TEST(ScenarioFile, AbsentKeysKeepTheDefaultAndPresentOnesOverride) {
  const Scenario s = parse_scenario_yaml("object: {mass_kg: 0.9}\nmotion: {waypoints: []}\n");
  Scenario want;
  want.object.mass_kg = 0.9;
  want.motion.waypoints.clear();
  EXPECT_TRUE(s == want);
  EXPECT_TRUE(parse_scenario_yaml("") == Scenario{});
  EXPECT_EQ(parse_scenario_yaml("physics: {engine: kinematic}").physics.engine,
            labmm::drivers::sim::world::PhysicsEngine::kKinematic);
}

TEST(ScenarioFile, UnknownKeysAreNamed) {
  EXPECT_EQ(error_of("objekt: {mass_kg: 0.5}"), "scenario.objekt: unknown key");
  EXPECT_EQ(error_of("object: {mass: 0.5}"), "scenario.object.mass: unknown key");
  EXPECT_EQ(error_of("motion: {waypoints: [{t_s: 0, dz_m: 1}]}"),
            "scenario.motion.waypoints[0].dz_m: unknown key");
  EXPECT_EQ(error_of("randomization: {mass: [0.3, 0.4]}"),
            "scenario.randomization.mass: unknown key");
}

TEST(ScenarioFile, OutOfRangeValuesAreNamedWithTheirRange) {
  EXPECT_EQ(error_of("object: {mass_kg: 2.5}"),
            "scenario.object.mass_kg: 2.5 is outside [0.3, 1.0]");
  EXPECT_EQ(error_of("camera: {fps: 0}"), "scenario.camera.fps: 0.0 is outside [1.0, 120.0]");
  EXPECT_EQ(error_of("randomization: {mass_kg: [0.2, 0.5]}"),
            "scenario.randomization.mass_kg[0]: 0.2 is outside [0.3, 1.0]");
  EXPECT_EQ(error_of("randomization: {friction: [0.8, 0.4]}"),
            "scenario.randomization.friction: min 0.8 is above max 0.4");
  EXPECT_EQ(error_of("camera: {supersample: 2}"),
            "scenario.camera.supersample: 2 must be odd (pixel centres on samples)");
  EXPECT_EQ(error_of("motion: {waypoints: [{t_s: 1}, {t_s: 1}]}"),
            "scenario.motion.waypoints[1].t_s: 1.0 is not after the previous point's 1.0");
  EXPECT_EQ(error_of("robot: {arm_q_rad: [0, 0, 0, 0, 0, 7]}"),
            "scenario.robot.arm_q_rad[5]: 7.0 is outside [-6.283185307, 6.283185307]");
}

TEST(ScenarioFile, WrongTypesAreNamed) {
  EXPECT_EQ(error_of("object: {mass_kg: heavy}"),
            "scenario.object.mass_kg: expected a number, got 'heavy'");
  EXPECT_EQ(error_of("object: 3"), "scenario.object: must be a map");
  EXPECT_EQ(error_of("physics: {engine: ode}"),
            "scenario.physics.engine: 'ode' is not kinematic or bullet");
  EXPECT_EQ(error_of("robot: {arm_q_rad: [0, 0]}"),
            "scenario.robot.arm_q_rad: expected a list of 6 joint angles");
  EXPECT_NE(error_of("object: {mass_kg: [").find("scenario: not valid YAML"), std::string::npos);
  EXPECT_THROW(load_scenario("/nonexistent/scenario.yaml"), ConfigError);
}

TEST(SampleTrial, IsAPureFunctionOfScenarioAndSeed) {
  const Scenario base;
  const auto cases = labmm::test::case_count(200);
  int differ = 0;
  for (std::uint64_t k = 0; k < cases; ++k) {
    const std::uint64_t seed = labmm::test::seed() * 1000003ULL + k;
    const Scenario a = labmm::drivers::sim::world::sample_trial(base, seed);
    EXPECT_TRUE(a == labmm::drivers::sim::world::sample_trial(base, seed));
    const Scenario b = labmm::drivers::sim::world::sample_trial(base, seed + 1);
    differ += (a == b) ? 0 : 1;
    const auto& r = base.randomization;
    EXPECT_GE(a.object.mass_kg, r.mass_kg.min);
    EXPECT_LE(a.object.mass_kg, r.mass_kg.max);
    EXPECT_GE(a.object.friction, r.friction.min);
    EXPECT_LE(a.object.friction, r.friction.max);
    EXPECT_GE(a.object.y_m - base.object.y_m, r.object_dy_m.min - 1e-12);
    EXPECT_LE(a.object.y_m - base.object.y_m, r.object_dy_m.max + 1e-12);
    EXPECT_GE(a.camera.gain, r.gain.min);
    EXPECT_LE(a.camera.gain, r.gain.max);
    EXPECT_LE(static_cast<int>(a.distractors.size()), r.max_distractors);
    if (a.occluder.end_s > a.occluder.start_s) {
      EXPECT_GE(a.occluder.fraction, r.occlusion_fraction.min);
      EXPECT_LE(a.occluder.fraction, r.occlusion_fraction.max);
    }
    // The randomisation ranges themselves are carried over (a trial can be re-drawn).
    EXPECT_TRUE(a.randomization == base.randomization);
  }
  EXPECT_EQ(differ, static_cast<int>(cases));
}

TEST(SampleTrial, FixedRangesGiveTheirValue) {
  Scenario base;
  base.randomization.mass_kg = {0.45, 0.45};
  base.randomization.max_distractors = 0;
  base.randomization.occlusion_probability = 0.0;
  const Scenario a = labmm::drivers::sim::world::sample_trial(base, 99);
  EXPECT_EQ(a.object.mass_kg, 0.45);
  EXPECT_TRUE(a.distractors.empty());
  EXPECT_LE(a.occluder.end_s, a.occluder.start_s);
}

}  // namespace
