// Every sub-command's numeric options through generated bad values: NaN, ±infinity, negative,
// too large (just above the stated bound, and absurdly), empty, the wrong type (text, a fraction
// for a whole number, a list of the wrong length). Each case must exit 2 with the option named on
// stderr, and with --json print exactly one JSON document ({"ok": false, ...}) on stdout.
//
// Case k visits option k mod N (N options below) with a bad-value class and a value drawn from the
// seed, so the first N·classes cases cover every pair; --cases sets the count (CI's is small,
// a soak passes more), --seed the values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "labmm/test/test_options.hpp"
#include "labmm_cli.hpp"

namespace {

using labmm::test::cli::Labmm;
using labmm::test::cli::one_document;
using labmm::test::cli::show;

enum class Kind {
  kReal,    // one number within [lo, hi] (or (lo, hi] with open_low)
  kWhole,   // a whole number within [lo, hi]
  kJoints,  // six angles within ±2π
  kPose,    // 16 numbers, a rigid transform within 100 m
  kSize,    // "W H", two positive numbers
};

struct OptionSpec {
  std::vector<std::string> before;  // the command (and what must precede the option)
  std::string option;
  Kind kind;
  double lo = 0.0;
  double hi = 0.0;
  std::vector<std::string> after = {};  // what must follow (a gripper action)
  bool json = true;                     // the command takes --json
};

const std::string kPose = "1 0 0 0.4 0 1 0 0.1 0 0 1 0.3 0 0 0 1";
const std::string kQ = "0 -1.57 0 -1.57 0 0";
constexpr double kU64 = 18446744073709551615.0;

std::vector<OptionSpec> options() {
  const std::vector<std::string> plan = {"plan", "--from", kQ, "--to", "0 -1.5 0 -1.57 0 0"};
  const std::vector<std::string> campaign = {"campaign", "--child-command", "/nonexistent", "--out",
                                             "/nonexistent/campaign"};
  const std::vector<std::string> grasp = {"grasp", "--object-pose", kPose, "--no-scene"};
  const std::vector<std::string> workspace = {"workspace", "--samples",      "100", "--map-voxel",
                                              "0.5",       "--orientations", "1"};
  std::vector<std::string> campaign_trials = campaign;
  campaign_trials.insert(campaign_trials.end(), {"--seed", "1"});
  std::vector<std::string> campaign_seed = campaign;
  campaign_seed.insert(campaign_seed.end(), {"--trials", "1"});
  std::vector<std::string> campaign_both = campaign_trials;
  campaign_both.insert(campaign_both.end(), {"--trials", "1"});
  // `campaign submit`: everything else valid, so a value let through reaches sbatch's absence
  // (exit 1) or another message, and the case fails.
  const std::vector<std::string> submit = {"campaign",     "submit", "--child-command",
                                           "/nonexistent", "--out",  "/nonexistent/submit"};
  const auto submit_with = [&submit](std::vector<std::string> more) {
    std::vector<std::string> a = submit;
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  return {
      {{"exec-demo", "--speed", "0"}, "--duration", Kind::kReal, 0.002, 86400.0},
      {{"exec-demo", "--duration", "0.01"}, "--speed", Kind::kReal, 0.0, 1e6},
      {{"exec-demo", "--duration", "0.01", "--speed", "0"}, "--seed", Kind::kWhole, 0.0, kU64},
      {{"sim"}, "--duration", Kind::kReal, 0.0, 86400.0},
      {{"sim", "--scenario", "/nonexistent.yaml"}, "--seed", Kind::kWhole, 0.0, kU64},
      {campaign_trials, "--trials", Kind::kWhole, 1.0, 1e6},
      {campaign_seed, "--seed", Kind::kWhole, 0.0, kU64},
      {campaign_both, "--jobs", Kind::kWhole, 1.0, 1024.0},
      {campaign_both, "--duration", Kind::kReal, 0.0, 86400.0},
      {campaign_both, "--trial-timeout", Kind::kReal, 0.0, 604800.0},
      {submit_with({"--seed", "1", "--shards", "1"}), "--trials", Kind::kWhole, 1.0, 1e6},
      {submit_with({"--trials", "1", "--shards", "1"}), "--seed", Kind::kWhole, 0.0, kU64},
      {submit_with({"--trials", "1", "--seed", "1"}), "--shards", Kind::kWhole, 1.0, 1e6},
      {submit_with({"--trials", "1", "--seed", "1", "--shards", "1"}), "--trial-timeout",
       Kind::kReal, 0.0, 604800.0},
      {{"run", "--config", "/nonexistent/robot.yaml"}, "--duration", Kind::kReal, 0.0, 86400.0},
      {{"ur-emulator", "--port-offset", "20000"}, "--duration", Kind::kReal, 0.0, 1e7, {}, false},
      {{"ur-emulator", "--duration", "0.01"},
       "--port-offset",
       Kind::kWhole,
       0.0,
       65535.0,
       {},
       false},
      {{"ur-emulator", "--duration", "0.01", "--port-offset", "20000"},
       "--idle-timeout",
       Kind::kReal,
       0.0,
       86400.0,
       {},
       false},
      {{"ur-emulator", "--duration", "0.01", "--port-offset", "20000"},
       "--urcap-port",
       Kind::kWhole,
       0.0,
       65535.0,
       {},
       false},
      {{"gripper", "--simulated"}, "--object-width-m", Kind::kReal, 0.0, 0.05, {"status"}},
      {{"gripper", "--simulated"}, "--slave", Kind::kWhole, 1.0, 247.0, {"status"}},
      {{"gripper", "--simulated"}, "--timeout-ms", Kind::kWhole, 5.0, 5000.0, {"status"}},
      {{"gripper", "--simulated", "close"}, "--speed", Kind::kReal, 0.02, 0.15},
      {{"gripper", "--simulated", "open"}, "--force", Kind::kReal, 20.0, 185.0},
      {workspace, "--seed", Kind::kWhole, 0.0, 9223372036854775807.0},
      {{"workspace", "--map-voxel", "0.5", "--orientations", "1"},
       "--samples",
       Kind::kWhole,
       1.0,
       1e8},
      {workspace, "--voxel", Kind::kReal, 0.001, 0.5},
      {{"workspace", "--samples", "100", "--orientations", "1"},
       "--map-voxel",
       Kind::kReal,
       0.01,
       0.5},
      {{"workspace", "--samples", "100", "--map-voxel", "0.5"},
       "--orientations",
       Kind::kWhole,
       1.0,
       4096.0},
      {plan, "--seed", Kind::kWhole, 0.0, kU64},
      {plan, "--iterations", Kind::kWhole, 1.0, 1e5},
      {plan, "--accel", Kind::kReal, 0.01, 40.0},
      {plan, "--resolution", Kind::kReal, 0.001, 0.5},
      {{"plan", "--to", kQ}, "--from", Kind::kJoints},
      {{"plan", "--from", kQ}, "--to", Kind::kJoints},
      {{"plan", "--from", kQ}, "--to-pose", Kind::kPose},
      {grasp, "--depth", Kind::kReal, -0.2, 0.2},
      {grasp, "--opening", Kind::kReal, 0.0, 0.05},
      {grasp, "--stand-off", Kind::kReal, 0.0, 0.5},
      {grasp, "--tilt-tolerance", Kind::kReal, 0.0, 1.5},
      {grasp, "--yaw-period", Kind::kReal, 0.0, 6.2832},
      {grasp, "--offset-range", Kind::kReal, 0.0, 0.1},
      {grasp, "--seed", Kind::kWhole, 0.0, kU64},
      {grasp, "--near", Kind::kJoints},
      {{"grasp", "--no-scene"}, "--object-pose", Kind::kPose},
      {{"fk"}, "--q", Kind::kJoints},
      {{"ik"}, "--T", Kind::kPose},
      {{"ik", "--T", kPose}, "--near", Kind::kJoints},
      {{"detect", "--template", "/nonexistent/t.png", "--scene", "/nonexistent/s.png"},
       "--size",
       Kind::kSize},
  };
}

enum class Bad { kNan, kInfinity, kNegative, kHuge, kJustAbove, kEmpty, kWrongType };
constexpr int kBadClasses = 7;

std::string number(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

// One bad scalar of the class for an option with bounds [lo, hi] (a whole number for kWhole).
std::string bad_scalar(Bad b, bool whole, double lo, double hi, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  switch (b) {
    case Bad::kNan: {
      const char* v[] = {"nan", "NaN", "-nan", "nan(0x1)"};
      return v[rng() % 4];
    }
    case Bad::kInfinity: {
      const char* v[] = {"inf", "-inf", "infinity", "-Infinity", "1e400", "-1e400"};
      return v[rng() % 6];
    }
    case Bad::kNegative: {
      // Below the lower bound: -1 for a whole number (wrapped to 2^64 - 1 before), else a
      // random amount below lo.
      if (whole) return rng() % 2 == 0 ? "-1" : "-" + std::to_string(1 + rng() % 1000000);
      return number(lo - (1e-3 + u(rng)) * std::pow(10.0, static_cast<double>(rng() % 12)));
    }
    case Bad::kHuge: {
      if (whole) {
        const char* v[] = {"18446744073709551616", "99999999999999999999999",
                           "340282366920938463463374607431768211456"};
        return hi >= kU64 ? v[rng() % 3] : (rng() % 2 == 0 ? "18446744073709551616" : "1e30");
      }
      return number((1.0 + u(rng)) * std::pow(10.0, 10.0 + static_cast<double>(rng() % 290)));
    }
    case Bad::kJustAbove: {
      if (whole) {
        if (hi >= kU64) return "18446744073709551616";
        return std::to_string(static_cast<std::uint64_t>(hi) + 1 + rng() % 3);
      }
      return number(hi + std::max(std::abs(hi) * 1e-6, 1e-9) * (1.0 + 9.0 * u(rng)));
    }
    case Bad::kEmpty:
      return "";
    case Bad::kWrongType: {
      if (whole) {
        const char* v[] = {"2.5", "1e3", "ten", "0x10", "+-3", "3 4", "true"};
        return v[rng() % 7];
      }
      const char* v[] = {"abc", "1.2.3", "one", "1,5", "true", "0.1m", "[1]"};
      return v[rng() % 7];
    }
  }
  return "";
}

// A list option (joints, pose, size) with one element replaced by a bad scalar, or a list of
// the wrong length / empty.
std::string bad_list(Kind kind, Bad b, std::mt19937_64& rng) {
  std::vector<std::string> v;
  if (kind == Kind::kJoints) v = {"0", "-1.57", "0", "-1.57", "0", "0"};
  if (kind == Kind::kPose) {
    std::istringstream in(kPose);
    for (std::string t; in >> t;) v.push_back(t);
  }
  if (kind == Kind::kSize) v = {"0.2", "0.1"};
  const std::size_t i = rng() % v.size();
  switch (b) {
    case Bad::kEmpty:
      return rng() % 2 == 0 ? "" : "   ";
    case Bad::kWrongType:
      if (rng() % 2 == 0) {
        v.pop_back();  // too few
      } else {
        v[i] = "x";
      }
      break;
    case Bad::kNegative:
      // Joints: below -2π; pose: a translation beyond -100 m (or a rotation entry: not a
      // rotation); size: not positive.
      if (kind == Kind::kJoints) v[i] = number(-6.2832 - 1e-3 * (1 + rng() % 1000));
      if (kind == Kind::kPose) v[3 + 4 * (rng() % 3)] = number(-100.5 - (rng() % 1000));
      if (kind == Kind::kSize) v[i] = rng() % 2 == 0 ? "0" : "-0.5";
      break;
    case Bad::kHuge:
    case Bad::kJustAbove:
      if (kind == Kind::kJoints) v[i] = b == Bad::kHuge ? "1e308" : "6.2832";
      if (kind == Kind::kPose) v[3 + 4 * (rng() % 3)] = b == Bad::kHuge ? "1e308" : "100.001";
      if (kind == Kind::kSize) v[i] = b == Bad::kHuge ? "1e400" : "inf";
      break;
    default:
      v[i] = bad_scalar(b, false, 0.0, 0.0, rng);
      break;
  }
  std::string s;
  for (const auto& t : v) s += (s.empty() ? "" : " ") + t;
  return s;
}

}  // namespace

TEST(CliOptionProperty, EveryBadNumberExitsTwoNamingTheOption) {
  Labmm labmm;
  ASSERT_TRUE(labmm.ready());
  const std::vector<OptionSpec> specs = options();
  const std::uint64_t cases = labmm::test::case_count(specs.size() * kBadClasses);
  std::mt19937_64 rng(labmm::test::seed());
  struct Drawn {
    std::vector<std::string> args;
    std::string option;
    bool json;
  };
  std::vector<Drawn> drawn;
  for (std::uint64_t k = 0; k < cases; ++k) {
    const OptionSpec& s = specs[k % specs.size()];
    // Round r gives option i the class (r + i) mod 7: seven rounds give every option every class.
    const Bad bad = static_cast<Bad>((k / specs.size() + k % specs.size()) % kBadClasses);
    const bool list = s.kind == Kind::kJoints || s.kind == Kind::kPose || s.kind == Kind::kSize;
    const std::string value = list ? bad_list(s.kind, bad, rng)
                                   : bad_scalar(bad, s.kind == Kind::kWhole, s.lo, s.hi, rng);
    std::vector<std::string> args = s.before;
    // Both spellings, "--opt value" and "--opt=value" (a value starting with '-' may be taken
    // for an option in the first): both must be refused.
    if (rng() % 2 == 0) {
      args.push_back(s.option + "=" + value);
    } else {
      args.insert(args.end(), {s.option, value});
    }
    args.insert(args.end(), s.after.begin(), s.after.end());
    const bool json = s.json && rng() % 2 == 0;
    if (json) args.push_back("--json");
    drawn.push_back({args, s.option, json});
  }
  std::vector<std::vector<std::string>> all;
  for (const Drawn& d : drawn) all.push_back(d.args);
  const auto runs = labmm.run_all(all, 4);
  std::uint64_t failures = 0;
  for (std::size_t k = 0; k < drawn.size() && failures < 10; ++k) {
    const auto& r = runs[k];
    const bool named = r.err.find(drawn[k].option) != std::string::npos;
    const auto doc = drawn[k].json ? one_document(r.out) : nlohmann::json();
    const bool json_ok = !drawn[k].json || (doc.is_object() && doc.value("ok", true) == false &&
                                            doc.contains("error"));
    if (r.exit_code != 2 || !named || !json_ok) {
      ++failures;
      ADD_FAILURE() << "case " << k << ": " << show(drawn[k].args) << "\n  exit " << r.exit_code
                    << (r.timed_out ? " (hung: killed)" : "") << "\n  stderr: " << r.err
                    << "\n  stdout: " << r.out;
    }
  }
}
