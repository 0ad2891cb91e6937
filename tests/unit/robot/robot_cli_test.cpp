// The fk, ik and workspace commands, run as the labmm binary: JSON on stdout, exit codes 0/1/2
// and messages that name the bad argument.
// GCC 12 at -O3 reports a false -Wrestrict inside std::string's operator+ (GCC bug 105329).
#pragma GCC diagnostic ignored "-Wrestrict"
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/forward_kinematics.hpp"
#include "labmm/core/robot/frames.hpp"

namespace robot = labmm::core::robot;

namespace {

struct CliRun {
  int code = -1;
  std::string out;
  std::string err;
};

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "labmm_robot_cli_" + name;
}

CliRun run(const std::string& args) {
  const std::string err_file = temp_path("stderr.txt");
  const std::string cmd = std::string(LABMM_BINARY) + " " + args + " 2>" + err_file;
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream f(err_file);
  std::stringstream ss;
  ss << f.rdbuf();
  r.err = ss.str();
  return r;
}

std::string numbers(const double* v, int n) {
  std::ostringstream os;
  os.precision(17);
  for (int i = 0; i < n; ++i) os << (i ? " " : "") << v[i];
  return os.str();
}

std::string pose_arg(const robot::Pose& T) {
  double v[16];
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) v[4 * r + c] = T.matrix()(r, c);
  }
  return "\"" + numbers(v, 16) + "\"";
}

std::string joints_arg(const robot::Joints& q) {
  return "\"" + numbers(q.data(), 6) + "\"";
}

robot::Joints sample_q() {
  robot::Joints q;
  q << 0.4, -1.1, 1.2, -0.9, 1.0, 0.3;
  return q;
}

}  // namespace

TEST(RobotCli, FkPrintsTheFlangePose) {
  const auto m = robot::ur5e_model();
  const CliRun r = run("fk --model ur5e --q " + joints_arg(sample_q()) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("T").size(), 16U);
  const robot::Pose T = robot::fk_flange(m, sample_q());
  for (int k = 0; k < 16; ++k)
    EXPECT_NEAR(j["T"][static_cast<std::size_t>(k)].get<double>(), T.matrix()(k / 4, k % 4), 1e-15);
}

TEST(RobotCli, FkTcpFrameIsOffsetAlongTheFlangeZ) {
  const auto flange =
      nlohmann::json::parse(run("fk --q " + joints_arg(sample_q()) + " --json").out);
  const CliRun r = run("fk --q " + joints_arg(sample_q()) + " --frame tcp --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto tcp = nlohmann::json::parse(r.out);
  for (int row = 0; row < 3; ++row) {
    const double expected =
        flange["T"][4 * row + 3].get<double>() + 0.15 * flange["T"][4 * row + 2].get<double>();
    EXPECT_NEAR(tcp["T"][4 * row + 3].get<double>(), expected, 1e-12);
  }
}

TEST(RobotCli, FkBadInputExitsTwoNamingTheProblem) {
  CliRun r = run("fk --q \"1 2 3\" --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--q"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("expected 6"), std::string::npos) << r.err;
  // With --json, the error is the one document on stdout.
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["ok"], false);
  EXPECT_EQ(doc["error"]["kind"], "bad_input");
  r = run("fk --q \"1 2 3 4 5 nan\" --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("not finite"), std::string::npos) << r.err;
  r = run("fk --model ur10 --q \"0 0 0 0 0 0\" --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--model"), std::string::npos) << r.err;
  r = run("fk --q \"0 0 0 0 0 0\" --frame wrist --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--frame"), std::string::npos) << r.err;
  r = run("fk --q \"0 0 0 0 0 x\" --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("'x'"), std::string::npos) << r.err;
}

TEST(RobotCli, IkReturnsEveryBranchAndTheNearest) {
  const auto m = robot::ur5e_model();
  const robot::Joints q = sample_q();
  const CliRun r = run("ik --model ur5e --T " + pose_arg(robot::fk_flange(m, q)) + " --near " +
                       joints_arg(q) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "ok");
  ASSERT_EQ(j["solutions"].size(), 8U);
  const auto nearest = j["nearest"].get<std::size_t>();
  for (std::size_t k = 0; k < 8; ++k) {
    robot::Joints v;
    for (int i = 0; i < 6; ++i) v[i] = j["solutions"][k][static_cast<std::size_t>(i)].get<double>();
    EXPECT_LT(
        (robot::fk_flange(m, v).matrix() - robot::fk_flange(m, q).matrix()).cwiseAbs().maxCoeff(),
        1e-9);
    if (k == nearest) {
      EXPECT_LT((v - q).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
}

TEST(RobotCli, IkAliasesAndTcpFrame) {
  const auto m = robot::ur5e_model();
  const robot::Joints q = sample_q();
  CliRun r = run("ik --T " + pose_arg(robot::fk_flange(m, q)) + " --aliases --json");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["solutions"].size(), 8U * 64U);  // every joint strictly inside (-π, π], not 0
  EXPECT_TRUE(j["nearest"].is_null());
  for (const auto& s : j["solutions"]) {
    for (const auto& v : s) EXPECT_LE(std::abs(v.get<double>()), 2.0 * M_PI);
  }
  const robot::Pose tcp = robot::fk_frame(m, robot::ArmFrames{}, q, robot::Frame::kTcp);
  r = run("ik --T " + pose_arg(tcp) + " --frame tcp --near " + joints_arg(q) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  const auto& best = j["solutions"][j["nearest"].get<std::size_t>()];
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(best[static_cast<std::size_t>(i)].get<double>(), q[i], 1e-9);
}

TEST(RobotCli, IkUnreachableAndSingularStatuses) {
  CliRun r = run("ik --T \"1 0 0 3 0 1 0 0 0 0 1 0 0 0 0 1\" --json");
  EXPECT_EQ(r.code, 1);
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "unreachable");
  EXPECT_TRUE(j["solutions"].empty());
  EXPECT_TRUE(j["nearest"].is_null());

  const auto m = robot::ur5e_model();
  robot::Joints q = sample_q();
  q[4] = 0.0;
  q[5] = 0.7;
  r = run("ik --T " + pose_arg(robot::fk_flange(m, q)) + " --near " + joints_arg(q) + " --json");
  EXPECT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "singular_wrist");
  const auto& best = j["solutions"][j["nearest"].get<std::size_t>()];
  EXPECT_NEAR(best[5].get<double>(), 0.7, 1e-12);
}

TEST(RobotCli, IkBadInputExitsTwo) {
  CliRun r = run("ik --T \"1 0 0 0 0 1 0 0 0 0 1 0 0 0 0\" --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--T"), std::string::npos) << r.err;
  r = run("ik --T \"2 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\" --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("rotation"), std::string::npos) << r.err;
  r = run("ik --T \"1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\" --near \"0 0 0\" --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--near"), std::string::npos) << r.err;
  r = run("ik --T \"1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\" --frame camera --json");
  EXPECT_EQ(r.code, 2);
}

TEST(RobotCli, WorkspaceWritesVolumeAndAReadablePng) {
  const std::string png = temp_path("workspace.png");
  std::remove(png.c_str());
  const CliRun r =
      run("workspace --model ur5e --samples 100000 --voxel 0.02 --map-voxel 0.2 --orientations 4 "
          "--png " +
          png + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["volume_m3"].get<double>(), 3.0);
  EXPECT_LT(j["volume_m3"].get<double>(), j["sphere_of_max_reach_m3"].get<double>() * 1.05);
  EXPECT_GT(j["map"]["reachable_volume_m3"].get<double>(), 0.5);
  const cv::Mat img = cv::imread(png, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty()) << "OpenCV cannot decode " << png;
  EXPECT_EQ(img.rows * 2 + 8, img.cols);
  EXPECT_EQ(run("workspace --samples 0 --json").code, 2);
  EXPECT_EQ(run("workspace --model ur3 --json").code, 2);
}
