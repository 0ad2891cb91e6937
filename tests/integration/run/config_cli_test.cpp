// Bad configuration files at the command line (issue 18's probe, items 8-10), as a table: the
// labmm binary with argv and a file's content -> the exit code and a substring of stderr naming
// the key or the file. Every case is refused when the file is read (exit 2, seconds at most):
// none runs a mission first, none is accepted.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "campaign/trial_set.hpp"
#include "labmm/drivers/camera/recorded_sequence_source.hpp"
#include "labmm/test/child_process.hpp"

namespace {

namespace fs = std::filesystem;

class ConfigCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/labmm_config_cli_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    fs::create_directories(dir_ / "seq");
    fs::create_directories(dir_ / "a_dir");
    const cv::Mat img(480, 640, CV_8UC3, cv::Scalar(30, 90, 200));
    ASSERT_TRUE(cv::imwrite((dir_ / "cover.png").string(), img));
    ASSERT_TRUE(cv::imwrite(
        (dir_ / "seq" / labmm::drivers::camera::RecordedSequenceSource::colour_name(0)).string(),
        img));
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }

  // robot.yaml for `run --check`, with `from` replaced by `to` (once).
  static std::string robot(const std::string& from = "", const std::string& to = "") {
    std::string y =
        "robot:\n"
        "  arm: {model: ur5e, host: 127.0.0.1, pc_host: 127.0.0.1}\n"
        "  base: {backend: simulated}\n"
        "  camera:\n    backend: recorded\n    recorded_dir: seq\n"
        "    intrinsics: {fx_px: 615, fy_px: 615, cx_px: 320, cy_px: 240}\n"
        "  gripper: {backend: simulated}\n"
        "  objects:\n    - {name: book, template: cover.png, width_m: 0.17, height_m: 0.24}\n"
        "  hand_eye:\n    flange_T_camera: [1, 0, 0, 0.075, 0, 1, 0, 0, 0, 0, 1, 0.04, 0, 0, 0, "
        "1]\n"
        "  base_T_arm: [1, 0, 0, 0.28, 0, 1, 0, 0, 0, 0, 1, 0.42, 0, 0, 0, 1]\n"
        "  task_table: {name: two_core, cpus: [0, 1]}\n";
    if (!from.empty()) {
      const auto at = y.find(from);
      EXPECT_NE(at, std::string::npos) << from;
      if (at != std::string::npos) y.replace(at, from.size(), to);
    }
    return y;
  }

  static std::string bin() {
    const char* b = std::getenv("LABMM_BIN");
    return b != nullptr ? b : "";
  }

  labmm::test::ProcessResult labmm(std::vector<std::string> args) const {
    args.insert(args.begin(), bin());
    return labmm::test::run_process(args, dir_ / "out.txt", dir_ / "err.txt");
  }

  fs::path dir_;
};

TEST_F(ConfigCliTest, GoodFilesPass) {
  const auto r = labmm({"run", "--config", write("robot.yaml", robot()).string(), "--check"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST_F(ConfigCliTest, BadFilesAreExitTwoAtLoadNamingTheKeyOrFile) {
  std::string many = "instruments:\n";
  for (int i = 0; i < 20000; ++i) many += "  - {name: i" + std::to_string(i) + "}\n";
  struct Case {
    std::string name;
    std::string file_text;  // written to <name>.yaml, which replaces FILE in argv
    std::vector<std::string> argv;
    std::string says;
  };
  const std::string dir = (dir_ / "a_dir").string();
  const std::vector<Case> cases = {
      // item 8: the wrong answer, or the right one too late
      {"sim_non_utf8",
       "name: caf\xE9\n",
       {"sim", "--scenario", "FILE", "--json"},
       "scenario.name: not valid UTF-8"},
      {"run_non_utf8",
       robot("name: book", "name: b\xE9k"),
       {"run", "--config", "FILE", "--check"},
       "robot.objects[0].name: not valid UTF-8"},
      {"sim_complex_key",
       "object:\n  ? [a, b]\n  : 1\n",
       {"sim", "--scenario", "FILE"},
       "scenario.object: a key must be a plain string"},
      {"sim_missing_texture",
       "object: {texture: no_such_cover.png}\n",
       {"sim", "--scenario", "FILE"},
       "scenario.object.texture: texture 'no_such_cover.png'"},
      {"campaign_missing_texture",
       "object: {texture: no_such_cover.png}\n",
       {"campaign", "--trials", "2", "--seed", "1", "--scenario", "FILE", "--out",
        (dir_ / "campaign_out").string()},
       "scenario.object.texture"},
      {"sim_instruments",
       many,
       {"sim", "--scenario", "FILE"},
       "scenario.instruments: 20000 items, at most 64"},
      {"detect_intrinsics_dir",
       "",
       {"detect", "--template", (dir_ / "cover.png").string(), "--size", "0.17 0.24", "--scene",
        (dir_ / "cover.png").string(), "--intrinsics", dir},
       "--intrinsics: '" + dir + "' is not a regular file"},
      // item 9: accepted though it should not be
      {"run_duplicate_key",
       robot("host: 127.0.0.1", "host: 127.0.0.1, host: 10.9.9.9"),
       {"run", "--config", "FILE", "--check"},
       "robot.arm.host: duplicate key"},
      {"sim_duplicate_key",
       "object: {mass_kg: 0.4, mass_kg: 0.9}\n",
       {"sim", "--scenario", "FILE"},
       "scenario.object.mass_kg: duplicate key"},
      {"run_second_document",
       robot() + "---\nrobot: {}\n",
       {"run", "--config", "FILE", "--check"},
       "robot: 2 YAML documents"},
      {"sim_second_document",
       "seed: 1\n---\nseed: 2\n",
       {"sim", "--scenario", "FILE"},
       "scenario: 2 YAML documents"},
      {"sim_scenario_dir",
       "",
       {"sim", "--scenario", dir},
       "--scenario: '" + dir + "' is not a regular file"},
      {"campaign_scenario_dir",
       "",
       {"campaign", "--trials", "2", "--seed", "1", "--scenario", dir, "--out",
        (dir_ / "campaign_out").string()},
       "is not a regular file"},
      {"run_config_dir", "", {"run", "--config", dir, "--check"}, "--config: '" + dir + "'"},
      {"sim_cx",
       "camera: {cx_px: 9999}\n",
       {"sim", "--scenario", "FILE"},
       "scenario.camera.cx_px: 9999.0 is outside"},
      {"run_hand_eye_5m",
       robot("0, 1, 0, 0, 0, 0, 1, 0.04", "0, 1, 0, 5, 0, 0, 1, 0.04"),
       {"run", "--config", "FILE", "--check"},
       "robot.hand_eye.flange_T_camera: the camera is"},
      {"run_base_T_arm_999m",
       robot("0, 1, 0, 0, 0, 0, 1, 0.42", "0, 1, 0, 0, 0, 0, 1, 999"),
       {"run", "--config", "FILE", "--check"},
       "robot.base_T_arm: the arm is 999"},
      {"run_cpus_twice",
       robot("cpus: [0, 1]", "cpus: [1, 1]"),
       {"run", "--config", "FILE", "--check"},
       "robot.task_table.cpus: both table cores"},
      {"run_cpu_absent",
       robot("cpus: [0, 1]", "cpus: [0, 1000]"),
       {"run", "--config", "FILE", "--check"},
       "robot.task_table.cpus[1]: CPU 1000 is not one this process may run on"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    std::vector<std::string> argv = c.argv;
    for (std::string& a : argv) {
      if (a == "FILE") a = write(c.name + ".yaml", c.file_text).string();
    }
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = labmm(argv);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  }
  EXPECT_FALSE(fs::exists(dir_ / "campaign_out" / "trials.jsonl"));  // refused before starting
}

// item 10: a merge reads only whole, valid records; a whole invalid last line is not "torn".
TEST_F(ConfigCliTest, MergeRefusesAWholeInvalidLineNamingFileAndLine) {
  using labmm::firmware::campaign::trial_seed;
  const auto record = [](std::uint64_t i, std::uint64_t seed) {
    return nlohmann::json{
        {"trial", i},         {"trial_seed", seed}, {"campaign_seed", 5}, {"scenario", "default"},
        {"status", "failed"}, {"reason", "x"},      {"wall_time_s", 1.0}}
        .dump();
  };
  auto missing = nlohmann::json::parse(record(1, trial_seed(5, 1)));
  missing.erase("reason");
  struct Case {
    std::string name;
    std::string second_line;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"wrong_seed", record(1, 12345) + "\n", "trials.jsonl:2: trial 1 of campaign seed 5"},
      {"max_index", record(~std::uint64_t{0}, 7) + "\n",
       "trials.jsonl:2: trial 18446744073709551615"},
      {"missing_field", missing.dump() + "\n", "trials.jsonl:2: key 'reason'"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path shard = dir_ / c.name;
    fs::create_directories(shard);
    write(c.name + "/trials.jsonl", record(0, trial_seed(5, 0)) + "\n" + c.second_line);
    const auto r = labmm(
        {"campaign", "--merge", shard.string(), "--out", (dir_ / (c.name + "_merged")).string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("torn"), std::string::npos) << r.err;
  }
  // A line without its newline is the one kind of damage an interruption leaves: ignored.
  const fs::path torn = dir_ / "torn";
  fs::create_directories(torn);
  write("torn/trials.jsonl", record(0, trial_seed(5, 0)) + "\n" + record(1, 12345));
  const auto r =
      labmm({"campaign", "--merge", torn.string(), "--out", (dir_ / "torn_merged").string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("torn"), std::string::npos) << r.err;
}

}  // namespace
