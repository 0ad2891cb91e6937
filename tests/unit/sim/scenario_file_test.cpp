// Scenario files: the default file is the embedded default; unknown keys, wrong types and values
// out of range are ConfigErrors that name the key path; sample_trial is a pure function of
// (scenario, seed) and stays inside the randomisation ranges.
#include <gtest/gtest.h>

#include <string>
#include <vector>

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

// The probe's cases (issue 18, items 8 and 9): each refused when the file is read, naming the
// key, not a failure minutes into a trial (or a campaign of failed trials).
TEST(ScenarioFile, WhatWouldFailLaterOrMisleadIsRefusedAtLoadNamingTheKey) {
  std::string many = "instruments:\n";
  for (int i = 0; i < 20000; ++i) many += "  - {name: i" + std::to_string(i) + "}\n";
  struct Case {
    std::string yaml;
    std::string message_starts;
  };
  const std::vector<Case> cases = {
      {"object: {texture: no_such_texture.png}",
       "scenario.object.texture: texture 'no_such_texture.png' is not an image in"},
      {"distractors: [{texture: ../etc/passwd}]",
       "scenario.distractors[0].texture: texture '../etc/passwd' is not an image"},
      {"occluder: {texture: nope.png}", "scenario.occluder.texture: texture 'nope.png'"},
      {many, "scenario.instruments: 20000 items, at most 64"},
      {"camera: {cx_px: 9999}", "scenario.camera.cx_px: 9999.0 is outside [0.0, 640.0]"},
      {"camera: {width_px: 320, height_px: 240, cy_px: 300}",
       "scenario.camera.cy_px: 300.0 is outside [0.0, 240.0]"},
      {"name: caf\xE9", "scenario.name: not valid UTF-8"},
      {"object: {mass_kg: 0.4, mass_kg: 0.9}", "scenario.object.mass_kg: duplicate key"},
      {"name: a\n---\nname: b\n", "scenario: 2 YAML documents"},
      {"? [a, b]\n: 1\n", "scenario: a key must be a plain string"},
  };
  for (const Case& c : cases) {
    const std::string e = error_of(c.yaml);
    EXPECT_EQ(e.rfind(c.message_starts, 0), 0u) << c.yaml.substr(0, 80) << " -> " << e;
  }
  // A principal point on the image's edge is still inside it.
  EXPECT_EQ(error_of("camera: {width_px: 320, height_px: 240, cx_px: 160, cy_px: 120}"),
            "(no error)");
  try {
    load_scenario("/tmp");
    ADD_FAILURE() << "a directory read as the default scene";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--scenario: '/tmp' is not a regular file", 0), 0u)
        << e.what();
  }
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
