// `labmm ur-emulator` as a user starts it: a host name resolves (localhost), a name that does
// not is exit 2 naming --host, and every port it opens fits in 16 bits (--port-offset bounded).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "labmm/test/child_process.hpp"

namespace {

namespace fs = std::filesystem;

labmm::test::ProcessResult run(const std::vector<std::string>& args) {
  const char* bin = std::getenv("LABMM_BIN");
  EXPECT_NE(bin, nullptr);
  std::vector<std::string> argv{bin == nullptr ? "labmm" : bin, "ur-emulator"};
  argv.insert(argv.end(), args.begin(), args.end());
  const fs::path dir = fs::temp_directory_path();
  const std::string tag = std::to_string(::getpid());
  return labmm::test::run_process(argv, dir / ("ur_cli_" + tag + ".out"),
                                  dir / ("ur_cli_" + tag + ".err"));
}

TEST(UrEmulatorCli, AHostNameResolves) {
  const auto r = run({"--host", "localhost", "--port-offset", "1960", "--duration", "0.2"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"listening\":true"), std::string::npos) << r.out;
}

TEST(UrEmulatorCli, AHostThatDoesNotResolveIsBadInputNamingTheOption) {
  const auto r =
      run({"--host", "no-such-host.invalid", "--port-offset", "1961", "--duration", "0.2"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--host"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("errno 0"), std::string::npos) << r.err;
}

TEST(UrEmulatorCli, AnAddressNotOfThisMachineIsBadInput) {
  const auto r = run({"--host", "192.0.2.1", "--port-offset", "1962", "--duration", "0.2"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("192.0.2.1"), std::string::npos) << r.err;
}

TEST(UrEmulatorCli, PortsNeverWrap) {
  // 30004 + 35531 = 65535 is the last port; one more would wrap to 0.
  const auto over = run({"--port-offset", "35532", "--duration", "0.2"});
  EXPECT_EQ(over.exit_code, 2);
  EXPECT_NE(over.err.find("--port-offset"), std::string::npos) << over.err;
  const auto last = run({"--port-offset", "35531", "--duration", "0.2"});
  EXPECT_EQ(last.exit_code, 0) << last.err;
  EXPECT_NE(last.out.find("\"rtde\":65535"), std::string::npos) << last.out;
}

}  // namespace
