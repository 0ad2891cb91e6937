#include "mission/sim_trial.hpp"

#include <chrono>
#include <cmath>

#include "config/config_error.hpp"
#include "config/scenario_file.hpp"
#include "labmm/core/runtime/latest_reader.hpp"
#include "labmm/core/runtime/virtual_executive.hpp"
#include "labmm/drivers/linux/monotonic_clock.hpp"
#include "labmm/drivers/sim/world/sim_cell.hpp"
#include "mission/trial_draw.hpp"
#include "mission/trial_scorer.hpp"
#include "tasks/template_feature_cache.hpp"
#include "wiring/mission_system.hpp"
#include "wiring/task_stats_report.hpp"

namespace labmm::firmware::mission {

namespace {

namespace rt = core::runtime;
namespace world = drivers::sim::world;

constexpr double kFrameS = 0.002;
// The simulated book is seen within 0.2 s of the search when it is there: 4 s of nothing means
// an absent-object trial (docs/mission.md), and keeps those trials short.
constexpr double kSimSearchTimeoutS = 4.0;

// The workstation: 15 cm behind the scene's origin (where the lab scene draws the base), so a
// horizontal edge grasp of the book at the table's front edge leaves the arm unfolded (from the
// origin the pre-grasp flange would sit 0.24 m from the shoulder, in self-collision). The
// odometry frame starts at the base's start pose, so the goal is the workstation seen from there.
constexpr double kWorkstationXM = -0.15;

void workstation_from_start(const world::Scenario& sc, MissionOptions& o) {
  const double c = std::cos(sc.robot.base_yaw_rad), s = std::sin(sc.robot.base_yaw_rad);
  const double dx = kWorkstationXM - sc.robot.base_x_m, dy = -sc.robot.base_y_m;
  o.workstation_x_m = c * dx + s * dy;
  o.workstation_y_m = -s * dx + c * dy;
  o.workstation_yaw_rad = -sc.robot.base_yaw_rad;
  o.scene_base_x_m = kWorkstationXM;
  o.scene_base_y_m = 0.0;
  // Look where the book rests (the DH base frame at the workstation, the mount on the base).
  o.observe_target_m = {sc.object.x_m - kWorkstationXM - sc.robot.mount_x_m,
                        sc.object.y_m - sc.robot.mount_y_m,
                        sc.table.height_m - sc.robot.mount_z_m + sc.object.thickness_m};
}

struct TrialSetup {
  world::Scenario scenario;
  std::uint64_t seed = 0;
  int redraws = 0;
  bool present = true;
};

TrialSetup set_up_trial(const SimTrialOptions& opt, bool& bad_input) {
  TrialSetup t;
  try {
    t.scenario =
        opt.scenario.empty() ? world::default_scenario() : config::load_scenario(opt.scenario);
  } catch (const config::ConfigError&) {
    bad_input = true;
    throw;
  }
  t.seed = opt.seed_given ? opt.seed : t.scenario.seed;
  if (opt.randomize) {
    DrawnTrial drawn = draw_possible_trial(t.scenario, t.seed);
    t.scenario = std::move(drawn.scenario);
    t.redraws = drawn.redraws;
    t.present = !object_absent_trial(t.seed);
  }
  return t;
}

}  // namespace

void warm_sim_trial(const SimTrialOptions& opt) {
  bool bad_input = false;
  const TrialSetup t = set_up_trial(opt, bad_input);
  // The cell loads and crops the cover texture exactly as the trial's will (its template).
  const world::SimCell cell(t.scenario, t.seed);
  warm_perception_template_features(cell.object_template_image(), cell.object_width_m(),
                                    cell.object_height_m());
}

int run_sim_trial_json(const SimTrialOptions& opt, std::FILE* out, std::FILE* err) {
  bool bad_input = false;
  try {
    const nlohmann::json j = run_sim_trial(opt, bad_input, err);
    std::fprintf(out, "%s\n", j.dump().c_str());
    std::fflush(out);
    return j.contains("interrupted") ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(err, "labmm sim: %s\n", e.what());
    const nlohmann::json doc = {
        {"ok", false},
        {"error", {{"kind", bad_input ? "configuration" : "internal"}, {"message", e.what()}}}};
    std::fprintf(out, "%s\n",
                 doc.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
    std::fflush(out);
    return bad_input ? 2 : 1;
  }
}

nlohmann::json run_sim_trial(const SimTrialOptions& opt, bool& bad_input, std::FILE* progress) {
  TrialSetup setup = set_up_trial(opt, bad_input);
  world::Scenario sc = std::move(setup.scenario);
  const std::uint64_t seed = setup.seed;
  const int redraws = setup.redraws;
  const bool present = setup.present;
  const double duration_s = opt.duration_s > 0.0 ? opt.duration_s : sc.duration_s;

  const auto wall0 = std::chrono::steady_clock::now();
  // The mission is told where the book should be (the workstation and its observation posture);
  // in an absent trial it is not there.
  MissionOptions mo;
  workstation_from_start(sc, mo);
  if (!present) sc.object.x_m += kAbsentShiftM;
  world::SimCell cell(sc, seed);
  drivers::linux::MonotonicClock wall;
  mo.object_thickness_m = sc.object.thickness_m;
  mo.timeout_s = duration_s;
  mo.search_timeout_s = kSimSearchTimeoutS;
  mo.seed = seed;
  MissionSystem system(
      MissionBackends{cell.base_can(), cell.base_config(), cell.ur_driver_streams(),
                      drivers::ur::UrDriverConfig{}, cell.gripper_port(), cell.camera(),
                      cell.camera_intrinsics(), cell.object_template_image(), cell.object_width_m(),
                      cell.object_height_m(), cell.flange_T_camera(), cell.base_T_arm(), &wall},
      mo);
  rt::VirtualExecutive exec(system.table(), cell.clock());
  exec.bind_tasks(system.tasks_by_id());
  exec.init_tasks();

  TrialScorer scorer;
  rt::MissionStatusMsg status;
  rt::GripperStatusMsg gripper;
  rt::ObjectPoseMsg pose;
  rt::LatestReader<rt::ObjectPoseMsg> pose_reader(system.object_pose_topic());
  std::uint64_t rendered = cell.frames_rendered();
  std::size_t printed_events = 0;
  const auto frames = static_cast<std::uint64_t>(std::llround(duration_s / kFrameS));
  std::uint64_t f = 0;
  // After the mission ends, a short tail lets the scorer see the hold settle (nothing changes
  // the controller's outputs any more).
  std::uint64_t tail = 0;
  const auto stopped = [&opt] { return opt.stop != nullptr && *opt.stop != 0; };
  for (; f < frames && tail < 25 && !stopped(); ++f) {
    exec.run_frames(1);
    if (opt.each_frame) opt.each_frame(static_cast<double>(f + 1) * kFrameS, cell, system);
    if (cell.frames_rendered() != rendered) {
      rendered = cell.frames_rendered();
      scorer.on_frame_rendered(rendered, cell.truth());
    }
    system.mission_status_topic().read(status);
    if (pose_reader.update(pose)) scorer.on_pose(pose, status.state);
    system.gripper_status_topic().read(gripper);
    scorer.on_tick(cell.truth(), gripper.holding, kFrameS);
    if (system.event_count() != printed_events) {
      const auto ev = system.events(exec.origin_ns());
      for (; printed_events < ev.size(); ++printed_events) {
        const MissionEvent& e = ev[printed_events];
        if (progress != nullptr)
          std::fprintf(progress, "labmm sim: %7.2f s  %-16.*s (%.*s)\n", e.t_s,
                       static_cast<int>(e.state.size()), e.state.data(),
                       static_cast<int>(e.reason.size()), e.reason.data());
      }
    }
    if (system.finished()) ++tail;
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const TrialScore& s = scorer.score();
  const bool interrupted = f < frames && tail < 25;  // the loop ended on the stop flag
  const std::string outcome = interrupted         ? std::string("interrupted")
                              : system.finished() ? std::string(system.outcome())
                                                  : "timeout";

  nlohmann::json events = nlohmann::json::array();
  for (const MissionEvent& e : system.events(exec.origin_ns())) {
    events.push_back({{"t_s", e.t_s}, {"state", e.state}, {"reason", e.reason}});
  }
  nlohmann::json doc = {{"hash", system.hash_hex()},
                        {"seed", seed},
                        {"scenario", sc.name},
                        {"randomized", opt.randomize},
                        {"trial_redraws", redraws},
                        {"object_present", present},
                        {"sim_time_s", static_cast<double>(f) * kFrameS},
                        {"wall_time_s", wall_s},
                        {"outcome", outcome},
                        {"grasp_success", s.grasp_success},
                        {"lift_m", s.lift_m},
                        {"held_s", s.held_s},
                        {"perception",
                         {{"frames", s.frames},
                          {"true_positives", s.true_positives},
                          {"false_positives", s.false_positives},
                          {"false_negatives", s.false_negatives},
                          {"true_negatives", s.true_negatives},
                          {"partial_frames", s.partial_frames},
                          {"tracking_frames", s.tracking_frames},
                          {"tracking_ok_frames", s.tracking_ok_frames},
                          {"pose_error_mm", s.pose_error_mm},
                          {"latency_ms", system.perception_latencies_ms()}}},
                        {"events", events},
                        {"tasks", task_stats_json(system.table(), exec)}};
  if (interrupted) doc["interrupted"] = true;
  return doc;
}

}  // namespace labmm::firmware::mission
