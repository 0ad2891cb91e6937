// `labmm` on the bad input a hostile but realistic user gives (issue 18's probe): each argv with
// the exit code it must end with and the argument its message must name; with --json, stdout
// holds exactly one JSON document also then. Before the fixes these wrapped (-1 as 2^64 - 1),
// passed NaN (and hung), or decoded a PNG whose header claims 10^10 pixels.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "labmm_cli.hpp"

namespace {

using labmm::test::cli::Labmm;
using labmm::test::cli::one_document;
using labmm::test::cli::show;

struct Case {
  std::vector<std::string> args;
  int exit_code;
  std::string named;  // must appear on stderr
};

const std::string kPose = "1 0 0 0.4  0 1 0 0.1  0 0 1 0.3  0 0 0 1";

void expect_case(Labmm& labmm, const Case& c) {
  const auto r = labmm.run(c.args);
  EXPECT_FALSE(r.timed_out) << show(c.args) << " hung";
  EXPECT_EQ(r.exit_code, c.exit_code) << show(c.args) << "\n" << r.err;
  EXPECT_NE(r.err.find(c.named), std::string::npos) << show(c.args) << "\n" << r.err;
  const bool json = std::find(c.args.begin(), c.args.end(), "--json") != c.args.end();
  if (json) {
    const auto doc = one_document(r.out);
    ASSERT_TRUE(doc.is_object()) << show(c.args) << ": stdout is not one JSON document: '" << r.out
                                 << "'";
    EXPECT_EQ(doc.value("ok", true), false) << show(c.args) << "\n" << r.out;
    ASSERT_TRUE(doc.contains("error")) << r.out;
    EXPECT_NE(doc["error"]["message"].get<std::string>().find(c.named), std::string::npos) << r.out;
  } else {
    EXPECT_EQ(r.out, "") << show(c.args);
  }
}

// A PNG of 16 × 16 pixels whose header claims w × h.
std::string lying_png(const std::filesystem::path& dir, std::uint32_t w, std::uint32_t h) {
  std::vector<unsigned char> png;
  EXPECT_TRUE(cv::imencode(".png", cv::Mat(16, 16, CV_8UC3, cv::Scalar::all(7)), png));
  for (int k = 0; k < 4; ++k) {
    png[static_cast<std::size_t>(16 + k)] = static_cast<unsigned char>(w >> (24 - 8 * k));
    png[static_cast<std::size_t>(20 + k)] = static_cast<unsigned char>(h >> (24 - 8 * k));
  }
  const auto path = dir / ("lying_" + std::to_string(w) + "x" + std::to_string(h) + ".png");
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  return path.string();
}

}  // namespace

TEST(CliBadInput, NumbersThatWrappedOrPassedAsNanExitTwoNamingTheOption) {
  Labmm labmm;
  ASSERT_TRUE(labmm.ready());
  const std::string out = (labmm.dir() / "c").string();
  const std::vector<Case> cases = {
      {{"campaign", "--trials", "-1", "--seed", "1", "--out", out}, 2, "--trials"},
      {{"campaign", "--merge", out, "--trials", "-1", "--out", out + "-m"}, 2, "--trials"},
      {{"campaign", "--trials", "3", "--seed", "1", "--jobs", "-1", "--out", out}, 2, "--jobs"},
      {{"campaign", "--trials", "3", "--seed", "-1", "--out", out}, 2, "--seed"},
      {{"campaign", "--trials", "3", "--seed", "18446744073709551616", "--out", out}, 2, "--seed"},
      {{"campaign", "--trials", "3", "--seed", "1", "--duration", "nan", "--out", out},
       2,
       "--duration"},
      {{"campaign", "--trials", "3", "--seed", "1", "--trial-timeout", "nan", "--out", out},
       2,
       "--trial-timeout"},
      {{"exec-demo", "--duration", "nan"}, 2, "--duration"},
      {{"exec-demo", "--speed", "nan"}, 2, "--speed"},
      {{"exec-demo", "--seed", "-1"}, 2, "--seed"},
      {{"ur-emulator", "--duration", "nan"}, 2, "--duration"},
      {{"sim", "--duration", "nan"}, 2, "--duration"},
      {{"sim", "--seed", "-1"}, 2, "--seed"},
      {{"run", "--config", "/nonexistent/robot.yaml", "--duration", "nan"}, 2, "--duration"},
      {{"gripper", "--simulated", "--object-width-m", "nan", "status"}, 2, "--object-width-m"},
      {{"plan", "--from", "0 -1.57 0 -1.57 0 0", "--to", "0 -1.5 0 -1.57 0 0", "--accel", "inf"},
       2,
       "--accel"},
      {{"plan", "--from", "0 -1.57 0 -1.57 0 0", "--to", "0 -1.5 0 -1.57 0 0", "--accel", "1e-300"},
       2,
       "--accel"},
      {{"workspace", "--samples", "2000000000"}, 2, "--samples"},
      {{"fk", "--q", "100 0 0 0 0 0"}, 2, "--q"},
      {{"ik", "--T", kPose, "--near", "1e308 0 0 0 0 0"}, 2, "--near"},
      {{"ik", "--T", "1 0 0 1e308  0 1 0 0  0 0 1 0  0 0 0 1"}, 2, "--T"},
  };
  for (const Case& c : cases) expect_case(labmm, c);
}

TEST(CliBadInput, EveryJsonCommandPrintsOneDocumentOnBadInput) {
  Labmm labmm;
  ASSERT_TRUE(labmm.ready());
  const std::string out = (labmm.dir() / "c").string();
  const std::vector<Case> cases = {
      // Refused by CLI11 before the command runs.
      {{"exec-demo", "--duration", "nan", "--json"}, 2, "--duration"},
      {{"sim", "--duration", "-1", "--json"}, 2, "--duration"},
      {{"workspace", "--samples", "-1", "--json"}, 2, "--samples"},
      {{"campaign", "--trials", "-1", "--seed", "1", "--out", out, "--json"}, 2, "--trials"},
      {{"run", "--config", "/nonexistent/robot.yaml", "--duration", "inf", "--json"},
       2,
       "--duration"},
      {{"gripper", "--simulated", "--slave", "0", "status", "--json"}, 2, "--slave"},
      {{"fk", "--json"}, 2, "--q"},
      // "--q=" is an empty value, not a request to read the next argument as one.
      {{"fk", "--q=", "--json"}, 2, "--q"},
      {{"plan", "--from", "0 0 0 0 0 0", "--to=", "--json"}, 2, "--to"},
      // Refused by the command itself.
      {{"fk", "--q", "1 2 3", "--json"}, 2, "--q"},
      {{"ik", "--T", "1 2 3", "--json"}, 2, "--T"},
      {{"plan", "--from", "1 2", "--to", "0 0 0 0 0 0", "--json"}, 2, "--from"},
      {{"grasp", "--object-pose", kPose, "--opening", "nan", "--json"}, 2, "--opening"},
      {{"workspace", "--model", "ur10", "--json"}, 2, "--model"},
      {{"detect", "--template", "/nonexistent/t.png", "--size", "0.2 0.1", "--scene",
        "/nonexistent/s.png", "--json"},
       2,
       "--template"},
      {{"campaign", "--trials", "3", "--json"}, 2, "--seed"},
      {{"campaign", "--trials", "3", "--seed", "1", "--shard", "3/3", "--out", out, "--json"},
       2,
       "--shard"},
      {{"sim", "--scenario", "/nonexistent/scenario.yaml", "--json"}, 2, "scenario"},
  };
  for (const Case& c : cases) expect_case(labmm, c);
}

TEST(CliBadInput, DetectRefusesAnImageAboveThePixelCapBeforeDecoding) {
  Labmm labmm;
  ASSERT_TRUE(labmm.ready());
  const std::string tpl = lying_png(labmm.dir(), 16, 16);  // a true header
  // 100000² pixels made OpenCV assert; 20000² asked for 6.4 GB. Both are refused by header.
  for (const std::uint32_t side : {100000U, 20000U, 5001U}) {
    const std::string scene = lying_png(labmm.dir(), side, side);
    for (const bool json : {false, true}) {
      std::vector<std::string> args = {"detect",  "--template", tpl,  "--size",
                                       "0.2 0.2", "--scene",    scene};
      if (json) args.push_back("--json");
      Case c{args, 2, "--scene"};
      expect_case(labmm, c);
      const auto r = labmm.run(args);
      EXPECT_NE(r.err.find("megapixels"), std::string::npos) << r.err;
    }
  }
  // The template and the depth image pass the same check.
  const std::string huge = lying_png(labmm.dir(), 30000, 30000);
  expect_case(
      labmm,
      {{"detect", "--template", huge, "--size", "0.2 0.2", "--scene", tpl}, 2, "--template"});
}
