// `labmm detect` as a user runs it: real photos, a render with depth and intrinsics, an absent
// object, and bad inputs (exit 2 with a message naming the argument).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "labmm/core/vision/image_files.hpp"
#include "labmm/core/vision/rgbd_renderer.hpp"

namespace v = labmm::core::vision;

namespace {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

CliResult run(const std::string& args) {
  const std::string err_path = ::testing::TempDir() + "/labmm_detect_stderr.txt";
  const std::string cmd = std::string(LABMM_BINARY) + " detect " + args + " 2>" + err_path;
  CliResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) {
    return r;
  }
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) {
    r.out.append(buf.data(), n);
  }
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream e(err_path);
  std::ostringstream text;
  text << e.rdbuf();
  r.err = text.str();
  return r;
}

std::string doc(const char* name) {
  return std::string(v::kOpenCvDocData) + "/" + name;
}

std::string write_text(const char* name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST(DetectCli, FindsTheBoxAndPrintsOneJsonDocument) {
  const CliResult r = run("--template " + doc("box.png") + " --size \"0.2 0.1377\" --scene " +
                          doc("box_in_scene.png") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["detected"].get<bool>());
  ASSERT_EQ(j["H"].size(), 9U);
  ASSERT_EQ(j["corners"].size(), 4U);
  EXPECT_NEAR(j["corners"][0][0].get<double>(), 117.0, 4.0);
  EXPECT_NEAR(j["corners"][0][1].get<double>(), 160.0, 4.0);
  EXPECT_GE(j["inliers"].get<int>(), 40);
  EXPECT_TRUE(j["pose"].is_null());  // no intrinsics: no metric pose
  EXPECT_GE(j["latency_ms"].get<double>(), 0.0);
}

TEST(DetectCli, PoseFromARenderWithDepthAndIntrinsics) {
  const cv::Mat tex = v::load_opencv_doc_image("graf1.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(tex.empty());
  v::RenderScene s;
  v::TexturedPlane p;
  p.texture = tex;
  p.width_m = 0.24;
  p.height_m = 0.192;
  cv::Matx33d tilt;
  cv::Rodrigues(cv::Vec3d(0.3, -0.2, 0.5), tilt);
  p.r = tilt * cv::Matx33d(1, 0, 0, 0, -1, 0, 0, 0, -1);
  p.t_m = {0.03, 0.01, 0.55};
  s.planes.push_back(p);
  s.depth.noise = true;
  v::RgbdRenderer renderer;
  v::RenderedFrame f;
  renderer.render(s, f);
  const std::string dir = ::testing::TempDir();
  ASSERT_TRUE(cv::imwrite(dir + "/labmm_cli_scene.png", f.colour));
  ASSERT_TRUE(cv::imwrite(dir + "/labmm_cli_depth.png", f.depth_mm));
  ASSERT_TRUE(cv::imwrite(dir + "/labmm_cli_template.png", tex));
  const std::string k = write_text("labmm_cli_k.yaml", "fx: 615\nfy: 615\ncx: 320\ncy: 240\n");
  const std::string base =
      "--template " + dir + "/labmm_cli_template.png --size \"0.24 0.192\" --scene " + dir +
      "/labmm_cli_scene.png --depth " + dir + "/labmm_cli_depth.png --intrinsics ";
  const CliResult r = run(base + k + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["detected"].get<bool>());
  ASSERT_FALSE(j["pose"].is_null());
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(j["pose"]["t_m"][static_cast<std::size_t>(i)].get<double>(), p.t_m[i], 0.002);
  }
  EXPECT_EQ(j["pose"]["q_xyzw"].size(), 4U);
  EXPECT_EQ(j["pose"]["rpy_deg"].size(), 3U);
  EXPECT_EQ(j["pose"]["method"], "depth_plane");
  // OpenCV's own camera_matrix form gives the same answer.
  const std::string kcv =
      write_text("labmm_cli_k_cv.yaml",
                 "%YAML:1.0\ncamera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n"
                 "  data: [615., 0., 320., 0., 615., 240., 0., 0., 1.]\n");
  const CliResult r2 = run(base + kcv + " --json");
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_EQ(nlohmann::json::parse(r2.out)["pose"]["t_m"], j["pose"]["t_m"]);
  // Zero focal length: bad input.
  const CliResult r3 =
      run(base + write_text("labmm_cli_k0.yaml", "fx: 0\nfy: 615\ncx: 320\ncy: 240\n") + " --json");
  EXPECT_EQ(r3.exit_code, 2);
  EXPECT_NE(r3.err.find("--intrinsics"), std::string::npos) << r3.err;
  // With --json, the error is the one document on stdout.
  EXPECT_EQ(nlohmann::json::parse(r3.out)["error"]["kind"], "bad_input");
  // Depth of another size than the scene.
  cv::Mat small;
  cv::resize(f.depth_mm, small, cv::Size(320, 240), 0, 0, cv::INTER_NEAREST);
  ASSERT_TRUE(cv::imwrite(dir + "/labmm_cli_depth_small.png", small));
  const CliResult r4 =
      run("--template " + dir + "/labmm_cli_template.png --size \"0.24 0.192\" --scene " + dir +
          "/labmm_cli_scene.png --depth " + dir + "/labmm_cli_depth_small.png --intrinsics " + k);
  EXPECT_EQ(r4.exit_code, 2);
  EXPECT_NE(r4.err.find("--depth"), std::string::npos) << r4.err;
}

TEST(DetectCli, AbsentObjectExitsZeroWithDetectedFalse) {
  const CliResult r = run("--template " + doc("box.png") + " --size \"0.2 0.1377\" --scene " +
                          doc("fruits.jpg") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["detected"].get<bool>());
  EXPECT_TRUE(j["pose"].is_null());
}

TEST(DetectCli, BadInputsNameTheArgumentAndExitTwo) {
  const std::string scene = " --scene " + doc("box_in_scene.png");
  struct Case {
    std::string args;
    const char* named;
  };
  const Case cases[] = {
      {"--template /nonexistent/t.png --size \"0.2 0.1\"" + scene, "--template"},
      {"--template " + doc("box.png") + " --size \"0.2\"" + scene, "--size"},
      {"--template " + doc("box.png") + " --size \"-1 0.1\"" + scene, "--size"},
      {"--template " + doc("box.png") + " --size \"0.2 0.1\" --scene /nonexistent/s.png",
       "--scene"},
      {"--template " + doc("box.png") + " --size \"0.2 0.1\"" + scene +
           " --depth /nonexistent/d.png --intrinsics " +
           write_text("labmm_cli_ok.yaml", "fx: 500\nfy: 500\ncx: 256\ncy: 192\n"),
       "--depth"},
      {"--template " + doc("box.png") + " --size \"0.2 0.1\"" + scene + " --intrinsics " +
           write_text("labmm_cli_bad.yaml", "focal: 500\n"),
       "--intrinsics"},
      {"--template " + doc("box.png") + scene, "--size"},  // a required option missing (CLI11)
  };
  for (const Case& c : cases) {
    const CliResult r = run(c.args + " --json");
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.named), std::string::npos) << c.args << "\n" << r.err;
  }
}
