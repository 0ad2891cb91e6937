// `labmm plan` on good and bad input (exit codes 0, 1, 2 and their messages), and the scene file
// parser against the built-in scene.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "config/scene_config.hpp"

namespace {

struct CommandRun {
  int exit_code = -1;
  std::string out;  // stdout and stderr
};

CommandRun run(const std::string& args, bool merge_stderr = false) {
  const std::string cmd =
      std::string(LABMM_BINARY) + " plan " + args + (merge_stderr ? " 2>&1" : " 2>/dev/null");
  CommandRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) {
    return r;
  }
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) {
    r.out.append(buf.data(), n);
  }
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// Over the table (one of the IK branches of a tool-down pose at x 0.65, z 0.55).
const std::string kTable =
    "\"2.9350503534612375 -1.1972644192315816 0.9620412047912619 -1.3355731123545773 "
    "-1.5707963267948966 -1.7773386269234521\"";
// Into the lower shelf compartment (flange at 0.2, 0.53, 0.17, tool axis +y).
const std::string kShelfPose = "\"1 0 0 0.2  0 0 1 0.53  0 -1 0 0.17  0 0 0 1\"";

}  // namespace

TEST(PlanCommand, PlansTableToShelfByPose) {
  for (const char* planner : {"rrtconnect", "rrtstar"}) {
    const CommandRun r =
        run("--scene " + std::string(LABMM_SCENE_FILE) + " --from " + kTable + " --to-pose " +
            kShelfPose + " --planner " + planner + " --seed 3 --json");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["status"], "solved");
    EXPECT_GE(j["waypoints"].size(), 2U);
    EXPECT_GT(j["duration_s"].get<double>(), 0.0);
    EXPECT_GT(j["collision_checks"].get<int>(), 0);
    EXPECT_GE(j["planning_time_ms"].get<double>(), 0.0);
    EXPECT_EQ(j["goal_count"].get<int>(), 8);  // all IK branches became goals
    EXPECT_EQ(j["sample_count"].get<std::size_t>(),
              static_cast<std::size_t>(j["duration_s"].get<double>() / 0.002) + 1 +
                  (std::fmod(j["duration_s"].get<double>(), 0.002) > 0 ? 1 : 0));
  }
}

TEST(PlanCommand, SameSeedSameWaypoints) {
  const std::string args = "--from " + kTable + " --to-pose " + kShelfPose + " --seed 9 --json";
  const auto a = nlohmann::json::parse(run(args).out);
  const auto b = nlohmann::json::parse(run(args).out);
  EXPECT_EQ(a["waypoints"], b["waypoints"]);
  EXPECT_EQ(a["duration_s"], b["duration_s"]);
}

TEST(PlanCommand, StartInCollisionExitsOne) {
  // The arm reaching down through the table.
  const CommandRun r =
      run("--from \"3.1416 -0.3 0.6 -1.8 -1.5708 0\" --to \"0 -1.5708 0 -1.5708 0 0\" --json");
  EXPECT_EQ(r.exit_code, 1);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "start_in_collision");
  EXPECT_NE(j["detail"].get<std::string>().find("table"), std::string::npos);
}

TEST(PlanCommand, GoalInCollisionAndUnreachableExitOne) {
  const CommandRun r = run("--from " + kTable + " --to \"0 -1.5708 3.1 -1.5708 0 0\" --json");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "goal_in_collision");
  const CommandRun far =
      run("--from " + kTable + " --to-pose \"1 0 0 3  0 1 0 0  0 0 1 0  0 0 0 1\" --json");
  EXPECT_EQ(far.exit_code, 1);
  EXPECT_EQ(nlohmann::json::parse(far.out)["status"], "unreachable");
}

TEST(PlanCommand, NoPathWithinTheBudgetExitsOne) {
  const CommandRun r =
      run("--from " + kTable + " --to-pose " + kShelfPose + " --iterations 1 --json");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "no_path_within_budget");
}

TEST(PlanCommand, BadInputExitsTwoNamingTheArgument) {
  const std::string to = " --to \"0 -1.5708 0 -1.5708 0 0\"";
  const struct {
    std::string args;
    std::string names;
  } cases[] = {
      {"--from \"1 2 3\"" + to, "--from"},
      {"--from " + kTable + " --to \"a b c d e f\"", "--to"},
      {"--from " + kTable + to + " --planner prm", "--planner"},
      {"--from " + kTable, "--to"},
      {"--from " + kTable + to + " --to-pose " + kShelfPose, "--to"},
      {"--from " + kTable + " --to-pose \"1 0 0\"", "--to-pose"},
      {"--from " + kTable + to + " --scene /no/such/scene.yaml", "--scene"},
      {"--from " + kTable + to + " --accel -1", "--accel"},
      {"--to \"0 0 0 0 0 0\"", "--from"},
      // A resolution this small made every motion check pass unchecked (issue 18, item 2).
      {"--from \"0 -1.57 0 -1.57 0 0\" --to \"2.51 -0.60 1.59 -1.67 0.22 -1.34\" --seed 1 "
       "--resolution 1e-10 --json",
       "--resolution"},
      {"--from " + kTable + to + " --resolution 0.0009", "--resolution"},
      {"--from " + kTable + to + " --resolution nan", "--resolution"},
      {"--from " + kTable + to + " --accel inf", "--accel"},
      {"--from " + kTable + to + " --accel 1e-300", "--accel"},
      {"--from " + kTable + to + " --accel nan", "--accel"},
      {"--from " + kTable + to + " --seed -1", "--seed"},
      {"--from " + kTable + to + " --iterations 18446744073709551616", "--iterations"},
      {"--from \"0 0 0 0 0 100\"" + to, "--from"},
  };
  for (const auto& c : cases) {
    const CommandRun r = run(c.args, true);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.names), std::string::npos) << c.args << "\n" << r.out;
  }
}

TEST(SceneFile, DataFileMatchesTheBuiltInScene) {
  const auto file = labmm::firmware::config::load_scene_file(LABMM_SCENE_FILE);
  const auto builtin = labmm::planners::collision::default_lab_scene();
  ASSERT_EQ(file.objects.size(), builtin.objects.size());
  for (std::size_t i = 0; i < file.objects.size(); ++i) {
    const auto& a = file.objects[i];
    const auto& b = builtin.objects[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_TRUE(a.pose.isApprox(b.pose, 1e-12)) << a.name;
    EXPECT_TRUE(a.half_extents_m.isApprox(b.half_extents_m, 1e-12) ||
                a.half_extents_m == b.half_extents_m)
        << a.name;
    EXPECT_EQ(a.vertices_m.size(), b.vertices_m.size()) << a.name;
  }
}

TEST(SceneFile, ErrorsNameTheObjectAndKey) {
  using labmm::firmware::config::parse_scene_yaml;
  using labmm::firmware::config::SceneError;
  const struct {
    std::string yaml;
    std::string names;
  } cases[] = {
      {"objects: [{name: t, type: box, center: [0, 0], size: [1, 1, 1]}]", "'center'"},
      {"objects: [{name: t, type: box, center: [0, 0, 0], size: [1, -1, 1]}]", "'t'"},
      {"objects: [{name: t, type: cone, center: [0, 0, 0]}]", "'type'"},
      {"objects: [{name: t, type: box, center: [0, 0, x], size: [1, 1, 1]}]", "'center'"},
      {"objects: [{name: m, type: mesh, center: [0, 0, 0], vertices: [[0,0,0],[1,0,0],[0,1,0]], "
       "triangles: [[0,1,5]]}]",
       "'m'"},
      {"objects: 3", "'objects'"},
      {"[1, 2", "YAML"},
      {"frame: base_link\nobjects: []", "'frame'"},
  };
  for (const auto& c : cases) {
    try {
      parse_scene_yaml(c.yaml);
      ADD_FAILURE() << "accepted: " << c.yaml;
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(c.names), std::string::npos) << e.what();
    }
  }
}
