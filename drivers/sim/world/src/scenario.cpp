#include "labmm/drivers/sim/world/scenario.hpp"

#include "labmm/core/vision/seeded_rng.hpp"

namespace labmm::drivers::sim::world {

namespace {

double draw(core::vision::SeededRng& rng, const Range& r) {
  return r.min == r.max ? r.min : rng.uniform(r.min, r.max);
}

}  // namespace

Scenario default_scenario() {
  return Scenario{};
}

const std::vector<std::string>& distractor_textures() {
  static const std::vector<std::string> kTextures = {"messi5.jpg", "baboon.jpg",   "HappyFish.jpg",
                                                     "orange.jpg", "smarties.png", "butterfly.jpg",
                                                     "blox.jpg",   "apple.jpg"};
  return kTextures;
}

Scenario sample_trial(const Scenario& base, std::uint64_t seed) {
  // Each quantity draws from its own child stream, in a fixed order, so adding a quantity at the
  // end leaves the earlier ones of a seed unchanged.
  core::vision::SeededRng root(seed ^ 0x5C3A'11D0'7E57'C311ULL);
  Scenario s = base;
  const RandomizationSpec& r = base.randomization;

  core::vision::SeededRng pose = root.split();
  s.object.x_m += draw(pose, r.object_dx_m);
  s.object.y_m += draw(pose, r.object_dy_m);
  s.object.yaw_rad += draw(pose, r.object_dyaw_rad);

  core::vision::SeededRng body = root.split();
  s.object.mass_kg = draw(body, r.mass_kg);
  s.object.friction = draw(body, r.friction);

  core::vision::SeededRng motion = root.split();
  const double scale = draw(motion, r.motion_scale);
  const double time_scale = draw(motion, r.motion_time_scale);
  for (Waypoint& w : s.motion.waypoints) {
    w.t_s *= time_scale;
    w.dx_m *= scale;
    w.dy_m *= scale;
    w.dyaw_rad *= scale;
  }

  core::vision::SeededRng light = root.split();
  s.camera.gain = draw(light, r.gain);
  s.camera.bias = draw(light, r.bias);
  s.camera.blur_sigma_px = draw(light, r.blur_sigma_px);
  s.camera.read_noise_dn = draw(light, r.read_noise_dn);
  s.camera.depth_dropout = draw(light, r.depth_dropout);

  // Distractors: flat photos on the free part of the table, behind the book's path.
  core::vision::SeededRng clutter = root.split();
  s.distractors.clear();
  const int n =
      r.max_distractors > 0
          ? static_cast<int>(clutter.index(static_cast<std::uint64_t>(r.max_distractors) + 1))
          : 0;
  const auto& textures = distractor_textures();
  for (int i = 0; i < n; ++i) {
    DistractorSpec d;
    d.texture = textures[clutter.index(textures.size())];
    d.width_m = clutter.uniform(0.10, 0.18);
    d.height_m = d.width_m * clutter.uniform(0.6, 0.9);
    d.x_m = base.table.x_m + clutter.uniform(-0.05, 0.25);
    d.y_m = base.table.y_m + clutter.uniform(-0.45, 0.45);
    d.yaw_rad = clutter.uniform(-3.14159, 3.14159);
    s.distractors.push_back(d);
  }

  core::vision::SeededRng occl = root.split();
  if (occl.chance(r.occlusion_probability)) {
    const double last_t = s.motion.waypoints.empty() ? 4.0 : s.motion.waypoints.back().t_s;
    s.occluder.start_s = occl.uniform(1.0, last_t + 2.0);
    s.occluder.end_s = s.occluder.start_s + occl.uniform(0.5, 2.0);
    s.occluder.fraction = draw(occl, r.occlusion_fraction);
  } else {
    s.occluder.start_s = 0.0;
    s.occluder.end_s = 0.0;
  }
  return s;
}

}  // namespace labmm::drivers::sim::world
