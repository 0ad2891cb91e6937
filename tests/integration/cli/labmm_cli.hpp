#pragma once
// The labmm binary as a child process for the CLI tests: its path from LABMM_BIN, output in a
// temporary directory, and a wall-clock limit (a command that hangs on bad input is killed and
// counts as failing, exit -1, instead of stalling the test).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "labmm/test/child_process.hpp"

namespace labmm::test::cli {

struct Run {
  int exit_code = -1;  // -1: killed (by the test's limit or a signal)
  bool timed_out = false;
  int signal = 0;  // the signal that ended it (not the test's SIGKILL)
  std::string out;
  std::string err;
};

class Labmm {
 public:
  Labmm() {
    const char* bin = std::getenv("LABMM_BIN");
    bin_ = bin != nullptr ? bin : "";
    char tmpl[] = "/tmp/labmm_cli_test_XXXXXX";
    if (::mkdtemp(tmpl) != nullptr) dir_ = tmpl;
  }
  ~Labmm() {
    std::error_code ec;
    if (!dir_.empty()) std::filesystem::remove_all(dir_, ec);
  }
  Labmm(const Labmm&) = delete;
  Labmm& operator=(const Labmm&) = delete;

  bool ready() const { return !bin_.empty() && !dir_.empty(); }
  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path out_path() const { return dir_ / "stdout"; }
  std::filesystem::path err_path() const { return dir_ / "stderr"; }

  pid_t spawn(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {bin_};
    argv.insert(argv.end(), args.begin(), args.end());
    return spawn_process(argv, out_path(), err_path());
  }

  // Waits for `pid` at most `limit`, then kills it.
  Run finish(pid_t pid, std::chrono::milliseconds limit) {
    Run r;
    const auto deadline = std::chrono::steady_clock::now() + limit;
    int status = 0;
    for (;;) {
      const pid_t w = ::waitpid(pid, &status, WNOHANG);
      if (w == pid) break;
      if (w < 0 && errno != EINTR) return r;
      if (std::chrono::steady_clock::now() > deadline) {
        r.timed_out = true;
        ::kill(pid, SIGKILL);
        while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
        }
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (!r.timed_out && WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
    if (!r.timed_out && WIFSIGNALED(status)) r.signal = WTERMSIG(status);
    r.out = read_text_file(out_path());
    r.err = read_text_file(err_path());
    return r;
  }

  Run run(const std::vector<std::string>& args,
          std::chrono::milliseconds limit = std::chrono::seconds(20)) {
    return finish(spawn(args), limit);
  }

  // Runs every argv, `parallel` at a time (the binary's start-up, mostly the dynamic loader,
  // dominates a refused command), each with its own output files and the same limit.
  std::vector<Run> run_all(const std::vector<std::vector<std::string>>& all, std::size_t parallel,
                           std::chrono::milliseconds limit = std::chrono::seconds(20)) {
    struct Child {
      pid_t pid;
      std::size_t index;
      std::chrono::steady_clock::time_point deadline;
    };
    std::vector<Run> runs(all.size());
    std::vector<Child> children;
    std::size_t next = 0;
    const auto out = [this](std::size_t i) { return dir_ / ("out_" + std::to_string(i)); };
    const auto err = [this](std::size_t i) { return dir_ / ("err_" + std::to_string(i)); };
    while (next < all.size() || !children.empty()) {
      while (next < all.size() && children.size() < parallel) {
        std::vector<std::string> argv = {bin_};
        argv.insert(argv.end(), all[next].begin(), all[next].end());
        children.push_back({spawn_process(argv, out(next), err(next)), next,
                            std::chrono::steady_clock::now() + limit});
        ++next;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      for (auto it = children.begin(); it != children.end();) {
        Run& r = runs[it->index];
        int status = 0;
        pid_t w = ::waitpid(it->pid, &status, WNOHANG);
        if (w == 0 && std::chrono::steady_clock::now() > it->deadline) {
          r.timed_out = true;
          ::kill(it->pid, SIGKILL);
          while ((w = ::waitpid(it->pid, &status, 0)) < 0 && errno == EINTR) {
          }
        }
        if (w == 0) {
          ++it;
          continue;
        }
        if (w == it->pid && !r.timed_out && WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
        r.out = read_text_file(out(it->index));
        r.err = read_text_file(err(it->index));
        it = children.erase(it);
      }
    }
    return runs;
  }

 private:
  std::string bin_;
  std::filesystem::path dir_;
};

// Exactly one JSON document on stdout (json::parse refuses trailing content), or null.
inline nlohmann::json one_document(const std::string& out) {
  try {
    return nlohmann::json::parse(out);
  } catch (const nlohmann::json::exception&) {
    return nullptr;
  }
}

inline std::string show(const std::vector<std::string>& args) {
  std::string s = "labmm";
  for (const auto& a : args) s += " '" + a + "'";
  return s;
}

}  // namespace labmm::test::cli
