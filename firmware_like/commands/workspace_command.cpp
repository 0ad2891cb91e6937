// labmm workspace --model ur5e --samples N --png out.png [--json]
// Monte-Carlo reachable volume of the flange and a reachability map (fraction of sampled
// orientations the flange reaches per voxel), plotted as two sections: the vertical plane
// through joint 1 (x–z at y = 0) and the horizontal plane at shoulder height (x–y at z = d1).
// SIGINT/SIGTERM stop the sampling: the figures of what was sampled are printed with
// "interrupted": true (and no --png), then the process ends by that signal.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "commands/commands.hpp"
#include "commands/interrupt_scope.hpp"
#include "commands/json_error.hpp"
#include "commands/option_checks.hpp"
#include "commands/png_writer.hpp"
#include "commands/robot_cli.hpp"
#include "labmm/core/robot/workspace.hpp"

namespace labmm::firmware {
namespace {

// Fraction 0 (unreachable) is white; reachable voxels run dark blue → green → yellow.
std::array<std::uint8_t, 3> colour(float f) {
  if (!(f > 0.0F)) return {255, 255, 255};
  static constexpr std::array<std::array<float, 3>, 4> kAnchors = {
      {{{68, 1, 84}}, {{59, 82, 139}}, {{33, 145, 140}}, {{253, 231, 37}}}};
  const float t = std::clamp(f, 0.0F, 1.0F) * 3.0F;
  const auto i = static_cast<std::size_t>(std::min(t, 2.999F));
  const float u = t - static_cast<float>(i);
  std::array<std::uint8_t, 3> c{};
  for (std::size_t k = 0; k < 3; ++k) {
    c[k] = static_cast<std::uint8_t>(kAnchors[i][k] + u * (kAnchors[i + 1][k] - kAnchors[i][k]));
  }
  return c;
}

bool plot(const core::robot::ReachabilityMap& map, const std::string& path) {
  constexpr int kScale = 8;
  constexpr int kGap = 8;
  const int side = map.n * kScale;
  const int width = 2 * side + kGap;
  const int height = side;
  std::vector<std::uint8_t> rgb(
      static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3, 200);
  const int mid = map.n / 2;
  for (int py = 0; py < height; ++py) {
    const int row = map.n - 1 - py / kScale;  // up is +z (left) and +y (right)
    for (int px = 0; px < side; ++px) {
      const int col = px / kScale;
      const auto left = colour(map.at(col, mid, row));
      const auto right = colour(map.at(col, row, mid));
      for (std::size_t k = 0; k < 3; ++k) {
        rgb[(static_cast<std::size_t>(py) * static_cast<std::size_t>(width) +
             static_cast<std::size_t>(px)) *
                3 +
            k] = left[k];
        rgb[(static_cast<std::size_t>(py) * static_cast<std::size_t>(width) +
             static_cast<std::size_t>(px + side + kGap)) *
                3 +
            k] = right[k];
      }
    }
  }
  return write_png_rgb(path, width, height, rgb);
}

// 25 times the default: about as long as anyone waits for a volume figure (and stoppable).
constexpr std::uint64_t kMaxSamples = 100'000'000;

}  // namespace

void add_workspace_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("workspace", "Reachable volume and reachability map of the arm");
  struct Options {
    std::string model = "ur5e";
    long long samples = 4000000;
    long long seed = 1;
    double voxel_m = 0.005;
    double map_voxel_m = 0.05;
    int orientations = 16;
    std::string png;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("--model", opt->model, "Arm model: ur5e (default) or ur5");
  namespace oc = option_checks;
  cmd->add_option("--samples", opt->samples, "Joint-space samples for the volume (default 4e6)")
      ->check(oc::whole_in(1, kMaxSamples));
  cmd->add_option("--seed", opt->seed, "Generator seed (default 1)")
      ->check(oc::whole_in(0, INT64_MAX));
  cmd->add_option("--voxel", opt->voxel_m,
                  "Cross-section cell edge for the volume in m (default 0.005)")
      ->check(oc::finite_in(0.001, 0.5));
  cmd->add_option("--map-voxel", opt->map_voxel_m, "Reachability-map voxel edge in m (0.05)")
      ->check(oc::finite_in(0.01, 0.5));
  cmd->add_option("--orientations", opt->orientations, "Orientations per map voxel (default 16)")
      ->check(oc::whole_in(1, 4096));
  cmd->add_option("--png", opt->png, "Write the reachability-map sections to this PNG file");
  cmd->add_flag("--json", opt->json, "One JSON document on stdout");
  cmd->callback([opt, &exit_code] {
    namespace robot = core::robot;
    try {
      const robot::ArmModel model = robot_cli::parse_model(opt->model);
      if (opt->samples < 1) throw robot_cli::BadInput("--samples: must be at least 1");
      if (opt->seed < 0) throw robot_cli::BadInput("--seed: must not be negative");
      if (!(opt->voxel_m >= 0.001 && opt->voxel_m <= 0.5)) {
        throw robot_cli::BadInput("--voxel: must be within 0.001..0.5 m");
      }
      if (!(opt->map_voxel_m >= 0.01 && opt->map_voxel_m <= 0.5)) {
        throw robot_cli::BadInput("--map-voxel: must be within 0.01..0.5 m");
      }
      if (opt->orientations < 1 || opt->orientations > 4096) {
        throw robot_cli::BadInput("--orientations: must be within 1..4096");
      }
      const auto seed = static_cast<std::uint64_t>(opt->seed);
      const InterruptScope interrupt;
      const auto* stop = InterruptScope::flag();
      std::fprintf(stderr, "labmm workspace: sampling %llu joint configurations (SIGINT stops)\n",
                   static_cast<unsigned long long>(opt->samples));
      const robot::WorkspaceVolume vol =
          robot::reachable_volume(model, static_cast<std::uint64_t>(opt->samples), seed,
                                  opt->voxel_m, robot::WorkspacePoint::kFlange, stop);
      const robot::WorkspaceVolume wrist =
          robot::reachable_volume(model, static_cast<std::uint64_t>(opt->samples), seed,
                                  opt->voxel_m, robot::WorkspacePoint::kWrist, stop);
      const double half = vol.max_reach_m + opt->map_voxel_m;
      const robot::ReachabilityMap map =
          robot::reachability_map(model, half, opt->map_voxel_m, opt->orientations, seed + 1, stop);
      const bool interrupted = InterruptScope::requested();
      double mean = 0.0;
      std::size_t reachable = 0;
      for (const float f : map.fraction) {
        if (f > 0.0F) {
          mean += static_cast<double>(f);
          ++reachable;
        }
      }
      if (reachable > 0) mean /= static_cast<double>(reachable);
      bool png_ok = true;
      if (!opt->png.empty() && !interrupted) png_ok = plot(map, opt->png);
      const nlohmann::json out = {
          {"model", std::string(model.name)},
          {"volume_m3", vol.volume_m3},
          {"volume_fine_m3", vol.volume_fine_m3},
          {"volume_coarse_m3", vol.volume_coarse_m3},
          {"voxel_m", vol.voxel_m},
          {"samples", vol.samples},
          {"max_reach_m", vol.max_reach_m},
          {"sphere_of_max_reach_m3", 4.0 / 3.0 * M_PI * std::pow(vol.max_reach_m, 3)},
          {"wrist_volume_m3", wrist.volume_m3},
          {"wrist_max_reach_m", wrist.max_reach_m},
          {"map",
           {{"voxel_m", map.voxel_m},
            {"orientations", map.orientations},
            {"reachable_volume_m3", map.volume_above(0.0F)},
            {"dexterous_volume_m3", map.volume_above(0.999F)},
            {"mean_fraction_reachable_voxels", mean}}},
          {"png",
           opt->png.empty() || interrupted ? nlohmann::json(nullptr) : nlohmann::json(opt->png)},
          {"interrupted", interrupted}};
      if (opt->json) {
        std::printf("%s\n", out.dump().c_str());
      } else {
        std::printf(
            "%s flange reachable volume %.3f m^3 (cells %.3g m; %.3f with %.3g m), max reach %.3f "
            "m "
            "from the shoulder; wrist centre %.3f m^3; %llu samples\n",
            std::string(model.name).c_str(), vol.volume_m3, vol.voxel_m, vol.volume_coarse_m3,
            2.0 * vol.voxel_m, vol.max_reach_m, wrist.volume_m3,
            static_cast<unsigned long long>(vol.samples));
      }
      if (interrupted) {
        std::fprintf(stderr, "labmm workspace: interrupted (signal %d); the figures are partial\n",
                     InterruptScope::signal_number());
        InterruptScope::end_by_signal();
        exit_code = 1;
        return;
      }
      if (!png_ok) {
        std::fprintf(stderr, "labmm workspace: cannot write --png %s\n", opt->png.c_str());
        exit_code = 1;
        return;
      }
      exit_code = 0;
    } catch (const robot_cli::BadInput& e) {
      std::fprintf(stderr, "labmm workspace: %s\n", e.what());
      if (opt->json) print_json_error("bad_input", e.what());
      exit_code = 2;
    }
  });
}

}  // namespace labmm::firmware
