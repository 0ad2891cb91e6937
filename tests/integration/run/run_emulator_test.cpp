// `labmm run --config robot.yaml` end to end on loopback: the arm on a standalone
// `labmm ur-emulator --port-offset N` (real TCP: RTDE, primary, dashboard, reverse/trajectory/
// script-command), the camera on a recorded RGB-D sequence of the book rendered here with
// core/vision's renderer from the observation posture, the base on the simulated Puma drives
// (socketpair CAN) and the gripper on the simulated Hand-E behind a pty (real RTU bytes). It
// passes when the arm reaches the chosen grasp pose (settled, with the TCP on the book) and the
// gripper is commanded closed (seen in the simulated gripper's registers).
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "labmm/core/robot/dh_model.hpp"
#include "labmm/core/robot/forward_kinematics.hpp"
#include "labmm/core/robot/frames.hpp"
#include "labmm/core/vision/benchmark_assets.hpp"
#include "labmm/core/vision/synthetic_camera.hpp"
#include "labmm/drivers/camera/recorded_sequence_source.hpp"
#include "labmm/test/child_process.hpp"
#include "mission/camera_view.hpp"
#include "mission/mission_options.hpp"

namespace {

namespace fs = std::filesystem;
using labmm::test::read_text_file;
using labmm::test::spawn_process;
using labmm::test::wait_process;
using nlohmann::json;

constexpr double kThickness = 0.03;  // the book
// The book's x axis along -y of the base: the follow view (x axis hint: the object's x) is then
// the observation view (hint -y), so the recording stays consistent while the mission follows.
constexpr double kBookYaw = -1.5707963267948966;
// The cell of the simulation's default scene: the base stands 15 cm behind the lab scene's
// origin (a horizontal edge grasp from the origin would fold the arm into itself), the book on
// the table with its near edge over the table's front edge. Its face centre (DH base frame) is
// the mission's observation target.
constexpr double kSceneBaseXM = -0.15;
const Eigen::Vector3d kBookFace(0.675, -0.03, 0.33);
const double kTableZ = kBookFace.z() - kThickness;
constexpr int kPortOffset = 2650;  // beside the other loopback tests (ur: 1700)

std::string matrix(const Eigen::Isometry3d& t) {
  std::ostringstream ss;
  ss.precision(17);
  ss << "[";
  for (int k = 0; k < 16; ++k) ss << (k ? ", " : "") << t.matrix()(k / 4, k % 4);
  return ss.str() + "]";
}

// Renders `frames` frames of the book seen from `cam` (DH base frame) into dir, in the format
// drivers/camera's RecordedSequenceSource reads, preceded by `empty_frames` of the bare table
// (the base drives and the arm moves to the observation posture meanwhile: the recording is
// the view from that posture only) and followed by symbolic links that repeat the book frames
// up to `total_frames` (a long recording at no disk cost). Returns the object.
labmm::core::vision::SceneObject record_sequence(const fs::path& dir,
                                                 const labmm::core::robot::Pose& cam,
                                                 int empty_frames, int frames, int total_frames) {
  namespace vision = labmm::core::vision;
  const auto assets = vision::load_benchmark_assets();
  const vision::SceneObject object = assets.objects.at(0);
  vision::RenderScene scene;
  scene.background_normal = {0.0, 0.0, 1.0};
  scene.background_d = kTableZ;
  scene.supersample = 1;
  scene.photometric.read_noise_dn = 1.0;
  vision::TexturedPlane book;
  book.texture = object.texture;
  book.width_m = object.width_m;
  book.height_m = object.height_m;
  book.id = 1;
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(kBookYaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) book.r(i, j) = r(i, j);
  book.t_m = {kBookFace.x(), kBookFace.y(), kBookFace.z()};
  scene.planes.push_back(book);
  vision::RenderScene bare = scene;
  bare.planes.clear();
  vision::SyntheticCamera camera(scene);
  vision::SyntheticCamera bare_camera(bare);
  cv::Matx33d rc;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) rc(i, j) = cam.linear()(i, j);
  const cv::Vec3d tc(cam.translation().x(), cam.translation().y(), cam.translation().z());
  using Seq = labmm::drivers::camera::RecordedSequenceSource;
  for (int f = 0; f < empty_frames + frames; ++f) {
    vision::SyntheticCamera& source = f < empty_frames ? bare_camera : camera;
    if (f > 0 && f < empty_frames) {  // the bare table does not change: link to frame 0
      const auto i = static_cast<std::uint64_t>(f);
      fs::create_symlink(Seq::colour_name(0), dir / Seq::colour_name(i));
      fs::create_symlink(Seq::depth_name(0), dir / Seq::depth_name(i));
      continue;
    }
    source.capture(rc, tc, static_cast<std::int64_t>(f) * 33'333'333);
    labmm::core::runtime::RgbdFrame frame;
    EXPECT_EQ(source.try_next(frame), labmm::core::runtime::FrameStatus::kOk);
    const cv::Mat colour(frame.colour.height, frame.colour.width, CV_8UC3,
                         const_cast<std::uint8_t*>(frame.colour.data),
                         static_cast<std::size_t>(frame.colour.stride_bytes));
    const cv::Mat depth(frame.depth.height, frame.depth.width, CV_16UC1,
                        const_cast<std::uint16_t*>(frame.depth.data),
                        static_cast<std::size_t>(frame.depth.stride_bytes));
    EXPECT_TRUE(
        cv::imwrite((dir / Seq::colour_name(static_cast<std::uint64_t>(f))).string(), colour));
    EXPECT_TRUE(
        cv::imwrite((dir / Seq::depth_name(static_cast<std::uint64_t>(f))).string(), depth));
  }
  for (int f = empty_frames + frames; f < total_frames; ++f) {
    const auto src = static_cast<std::uint64_t>(empty_frames + (f - empty_frames) % frames);
    const auto i = static_cast<std::uint64_t>(f);
    fs::create_symlink(Seq::colour_name(src), dir / Seq::colour_name(i));
    fs::create_symlink(Seq::depth_name(src), dir / Seq::depth_name(i));
  }
  return object;
}

TEST(RunCommand, GraspsOnTheStandaloneEmulatorOverLoopback) {
  const char* bin = std::getenv("LABMM_BIN");
  ASSERT_NE(bin, nullptr);
  char tmpl[] = "/tmp/labmm_run_test_XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const fs::path dir = tmpl;
  fs::create_directories(dir / "seq");

  // The recorded view is the one from the observation posture; following at the same stand-off
  // keeps the camera there, so the recording stays consistent with the arm until the grasp.
  const labmm::firmware::MissionOptions mo;
  const Eigen::Vector3d target = kBookFace;
  const labmm::core::robot::Pose cam = labmm::firmware::mission::look_at_camera(
      target, mo.observe_stand_off_m, mo.view_elevation_rad, -Eigen::Vector3d::UnitY());
  // 8 s of bare table (30 fps), then the book for the rest of 120 s.
  const auto object = record_sequence(dir / "seq", cam, 240, 12, 3600);
  ASSERT_TRUE(cv::imwrite((dir / "cover.png").string(), object.texture));

  // The camera on the flange's +x, as in the simulated cell: the Hand-E's fingers travel across
  // the camera's side (along the flange's y), which is how the mission's edge grasp closes
  // (planners/collision turns its hand model the same way, from this calibration).
  labmm::core::robot::ArmFrames frames;
  frames.T_flange_camera = labmm::core::robot::Pose(Eigen::Translation3d(0.075, 0.0, 0.04));
  std::ofstream(dir / "robot.yaml")
      << "robot:\n"
      << "  arm: {model: ur5e, host: 127.0.0.1, port_offset: " << kPortOffset
      << ", pc_host: 127.0.0.1}\n"
      << "  base: {backend: simulated}\n"
      << "  camera:\n    backend: recorded\n    recorded_dir: seq\n"
      << "    intrinsics: {fx_px: 615, fy_px: 615, cx_px: 320, cy_px: 240}\n"
      << "  gripper: {backend: simulated, simulated_object_width_m: " << kThickness << "}\n"
      << "  objects:\n    - {name: book, template: cover.png, width_m: " << object.width_m
      << ", height_m: " << object.height_m << "}\n"
      << "  hand_eye:\n    flange_T_camera: " << matrix(frames.T_flange_camera) << "\n"
      << "  base_T_arm: " << matrix(labmm::core::robot::Pose(Eigen::Translation3d(0, 0, 0.45)))
      << "\n"
      << "  task_table: {name: two_core, cpus: [0, 1]}\n"
      << "  mission: {stand_off_m: " << mo.observe_stand_off_m << ", timeout_s: 90"
      << ", scene_base_x_m: " << kSceneBaseXM << ", observe_target_m: [" << kBookFace.x() << ", "
      << kBookFace.y() << ", " << kBookFace.z() << "]}\n";

  const pid_t emu =
      spawn_process({bin, "ur-emulator", "--port-offset", std::to_string(kPortOffset), "--running"},
                    dir / "emu.out", dir / "emu.err");
  ASSERT_TRUE(labmm::test::wait_for_text(dir / "emu.out", "listening", std::chrono::seconds(20)))
      << read_text_file(dir / "emu.err");

  const pid_t run = spawn_process(
      {bin, "run", "--config", (dir / "robot.yaml").string(), "--json", "--duration", "100"},
      dir / "run.out", dir / "run.err");
  const int rc = wait_process(run);
  ::kill(emu, SIGTERM);
  wait_process(emu);
  const std::string out = read_text_file(dir / "run.out"), err = read_text_file(dir / "run.err");
  std::fprintf(stderr, "%s", err.c_str());
  ASSERT_EQ(rc, 0) << err;
  const json j = json::parse(out);
  ASSERT_TRUE(j.contains("close")) << "the mission never closed the gripper: " << j.dump(1);

  // The arm reached the grasp pose: settled on its commanded joints, the TCP on the book.
  const json& close = j["close"];
  labmm::core::robot::Joints q;
  for (int i = 0; i < 6; ++i) {
    q[i] = close["q_rad"][static_cast<std::size_t>(i)].get<double>();
    EXPECT_NEAR(q[i], close["target_q_rad"][static_cast<std::size_t>(i)].get<double>(), 0.01) << i;
  }
  const Eigen::Vector3d tcp =
      (labmm::core::robot::fk_flange(labmm::core::robot::ur5e_model(), q) * frames.T_flange_tcp)
          .translation();
  const Eigen::Vector3d in_book =
      Eigen::AngleAxisd(-kBookYaw, Eigen::Vector3d::UnitZ()) * (tcp - kBookFace);
  EXPECT_LE(std::abs(in_book.x()), object.width_m / 2 + 0.02) << tcp.transpose();
  EXPECT_LE(std::abs(in_book.y()), object.height_m / 2 + 0.02) << tcp.transpose();
  EXPECT_LE(std::abs(in_book.z()), 0.04) << tcp.transpose();
  // The gripper was commanded closed (rGTO with rPR at the closed end), over the RTU link.
  ASSERT_TRUE(j.contains("simulated_gripper"));
  EXPECT_TRUE(j["simulated_gripper"]["go_to"].get<bool>());
  EXPECT_GE(j["simulated_gripper"]["position"].get<int>(), 250);
  // The executive's statistics by task name, in the JSON and on stderr.
  ASSERT_EQ(j["tasks"].size(), 8U);
  EXPECT_EQ(j["tasks"][0]["name"], "arm");
  EXPECT_GT(j["tasks"][0]["runs"].get<std::uint64_t>(), 1000U);
  EXPECT_GE(j["tasks"][0]["worst_response_ms"].get<double>(),
            j["tasks"][0]["p99_response_ms"].get<double>());
  EXPECT_NE(err.find("labmm run: task arm "), std::string::npos);
  std::fprintf(stderr, "outcome %s, hash %s, wall %.1f s\n",
               j["outcome"].get<std::string>().c_str(), j["hash"].get<std::string>().c_str(),
               j["wall_time_s"].get<double>());
  fs::remove_all(dir);
}

}  // namespace
