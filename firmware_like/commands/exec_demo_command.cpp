// `labmm exec-demo`: the executive with the reference task table, in virtual time, with stand-in
// workloads (each release takes 30..70 % of its budget, varied deterministically by --seed). Both
// cores run in one thread with the wall-clock executive's logical schedule; the world clock's
// step hook stands for the simulation's physics (1 ms steps). While it runs, the cores' stats
// topics are printed to stderr; at the end, the per-task table (or, with --json, one document).
// SIGINT/SIGTERM end the run early: the table of the frames run so far, "interrupted": true,
// then the process ends by that signal. Until the simulated mission exists, `./toolchain/dev demo`
// runs this.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <thread>
#include <vector>

#include "commands/commands.hpp"
#include "commands/interrupt_scope.hpp"
#include "commands/json_error.hpp"
#include "commands/option_checks.hpp"
#include "labmm/core/runtime/latest_reader.hpp"
#include "labmm/core/runtime/stand_in_task.hpp"
#include "labmm/core/runtime/virtual_executive.hpp"
#include "labmm/core/runtime/wiring_error.hpp"
#include "wiring/reference_task_table.hpp"

namespace labmm::firmware {
namespace {
namespace rt = core::runtime;

struct DemoOptions {
  double duration_s = 10.0;
  double speed = 1.0;  // simulated seconds per wall second; 0: as fast as possible
  std::uint64_t seed = 1;
  bool json = false;
  bool inject_overruns = false;
};

constexpr std::int64_t kPhysicsDtNs = 1'000'000;

double ms(std::int64_t ns) {
  return static_cast<double>(ns) / 1e6;
}

void print_live(const rt::TaskTable& table, const rt::ExecStatsMsg& m) {
  std::fprintf(stderr, "  t=%7.3f s core %u:", static_cast<double>(m.stamp_ns) / 1e9, m.core);
  for (std::uint8_t i = 0; i < m.task_count; ++i) {
    const auto& e = m.tasks[i];
    const auto name = table.spec(e.id).name;
    std::fprintf(stderr, " %.*s %llu runs R%.2f/%.2fms%s", static_cast<int>(name.size()),
                 name.data(), static_cast<unsigned long long>(e.runs), ms(e.worst_response_ns),
                 ms(e.analysed_response_ns), e.overruns + e.deadline_misses > 0 ? " OVR" : "");
  }
  std::fprintf(stderr, "\n");
}

nlohmann::json task_json(const rt::TaskTable& table, const rt::TaskStatsEntry& e) {
  const auto& s = table.spec(e.id);
  return {{"id", e.id},
          {"name", std::string(s.name)},
          {"core", s.core},
          {"period_ms", static_cast<double>(s.period_us) / 1e3},
          {"budget_ms", static_cast<double>(s.budget_us) / 1e3},
          {"priority", s.priority},
          {"overrun_policy", s.overrun == rt::OverrunPolicy::kHoldSafe ? "hold_safe" : "count"},
          {"runs", e.runs},
          {"overruns", e.overruns},
          {"deadline_misses", e.deadline_misses},
          {"worst_response_ms", ms(e.worst_response_ns)},
          {"p99_response_ms", ms(e.p99_response_ns)},
          {"analysed_response_ms", ms(e.analysed_response_ns)},
          {"worst_exec_ms", ms(e.worst_exec_ns)},
          {"worst_release_jitter_ms", ms(e.worst_release_jitter_ns)},
          {"p99_release_jitter_ms", ms(e.p99_release_jitter_ns)},
          {"worst_start_gap_ms", ms(e.worst_start_gap_ns)}};
}

int run_demo(const DemoOptions& o) {
  const rt::TaskTable table(reference_task_table(), kReferenceBaseFrameUs, kReferenceCores);
  std::fprintf(stderr, "%s", table.describe().c_str());

  rt::VirtualClock world;
  std::uint64_t physics_steps = 0;
  world.set_step_hook([&physics_steps](std::int64_t from, std::int64_t to) {
    physics_steps += static_cast<std::uint64_t>((to - from + kPhysicsDtNs - 1) / kPhysicsDtNs);
  });
  rt::VirtualExecutive exec(table, world);
  std::vector<std::unique_ptr<rt::VirtualWorkload>> loads;
  std::vector<std::unique_ptr<rt::HeartbeatTopic>> beats;
  std::vector<std::unique_ptr<rt::StandInTask>> tasks;
  std::vector<rt::CyclicTask*> ptrs;
  for (std::size_t id = 0; id < table.size(); ++id) {
    const auto& s = table.spec(id);
    const std::int64_t budget_ns = s.budget_us * 1000;
    loads.push_back(std::make_unique<rt::VirtualWorkload>(exec.cpu_clock(s.core)));
    beats.push_back(std::make_unique<rt::HeartbeatTopic>(s.name.data()));
    tasks.push_back(std::make_unique<rt::StandInTask>(s.name.data(), *loads.back(), budget_ns / 2,
                                                      *beats.back()));
    tasks.back()->vary_cost(budget_ns * 3 / 10, budget_ns * 7 / 10, o.seed * 1000 + id);
    if (o.inject_overruns) tasks.back()->inject_overrun(97, budget_ns);  // every 97th: 1.3..1.7x
    ptrs.push_back(tasks.back().get());
  }
  exec.bind_tasks(ptrs);
  exec.init_tasks();

  const auto base_ns = table.base_frame_ns();
  const auto total_frames =
      static_cast<std::uint64_t>(o.duration_s * 1e9 / static_cast<double>(base_ns));
  const std::uint64_t chunk = 250;  // 0.5 s of simulated time between live lines
  std::vector<rt::LatestReader<rt::ExecStatsMsg, 2>> stats;
  for (int c = 0; c < table.cores(); ++c) stats.emplace_back(exec.core(c).stats_topic());
  const auto wall0 = std::chrono::steady_clock::now();
  const InterruptScope interrupt;
  std::uint64_t done = 0;
  while (done < total_frames && !InterruptScope::requested()) {
    const std::uint64_t n = std::min(chunk, total_frames - done);
    exec.run_frames(n);
    done += n;
    for (auto& r : stats) {
      rt::ExecStatsMsg m;
      if (r.update(m)) print_live(table, m);
    }
    if (o.speed > 0) {
      const auto sim = std::chrono::nanoseconds(static_cast<std::int64_t>(
          static_cast<double>(done) * static_cast<double>(base_ns) / o.speed));
      // In short sleeps, so that a signal is answered within 50 ms.
      while (!InterruptScope::requested() && std::chrono::steady_clock::now() < wall0 + sim) {
        std::this_thread::sleep_until(std::min(
            wall0 + sim, std::chrono::steady_clock::now() + std::chrono::milliseconds(50)));
      }
    }
  }
  const bool interrupted = done < total_frames;

  std::vector<rt::TaskStatsEntry> entries;
  for (int c = 0; c < table.cores(); ++c) {
    const auto m = exec.core(c).stats_message(done, world.now_ns());
    entries.insert(entries.end(), m.tasks.begin(), m.tasks.begin() + m.task_count);
  }
  const double sim_s = static_cast<double>(done) * static_cast<double>(base_ns) / 1e9;
  if (o.json) {
    nlohmann::json doc = {{"mode", "virtual"},
                          {"seed", o.seed},
                          {"duration_s", sim_s},
                          {"base_frame_ms", ms(base_ns)},
                          {"frames", done},
                          {"physics_steps", physics_steps},
                          {"interrupted", interrupted},
                          {"tasks", nlohmann::json::array()}};
    for (const auto& e : entries) doc["tasks"].push_back(task_json(table, e));
    std::printf("%s\n", doc.dump(2).c_str());
  } else {
    std::printf("virtual run: %.3f s simulated, %llu frames of %.1f ms, %llu physics steps\n",
                sim_s, static_cast<unsigned long long>(done), ms(base_ns),
                static_cast<unsigned long long>(physics_steps));
    std::printf("%-3s %-11s %4s %7s %8s %6s %6s %9s %9s %9s %9s\n", "id", "task", "core", "runs",
                "overruns", "missed", "policy", "worst_ms", "p99_ms", "analys_ms", "jitter_ms");
    for (const auto& e : entries) {
      const auto& s = table.spec(e.id);
      std::printf(
          "%-3u %-11.*s %4d %7llu %8llu %6llu %6s %9.3f %9.3f %9.3f %9.3f\n", e.id,
          static_cast<int>(s.name.size()), s.name.data(), s.core,
          static_cast<unsigned long long>(e.runs), static_cast<unsigned long long>(e.overruns),
          static_cast<unsigned long long>(e.deadline_misses),
          s.overrun == rt::OverrunPolicy::kHoldSafe ? "hold" : "count", ms(e.worst_response_ns),
          ms(e.p99_response_ns), ms(e.analysed_response_ns), ms(e.worst_release_jitter_ns));
    }
  }
  if (interrupted) {
    std::fprintf(stderr, "labmm exec-demo: interrupted (signal %d) after %.3f s simulated\n",
                 InterruptScope::signal_number(), sim_s);
    InterruptScope::end_by_signal();
    return 1;
  }
  return 0;
}
}  // namespace

void add_exec_demo_command(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<DemoOptions>();
  auto* cmd = app.add_subcommand(
      "exec-demo",
      "Run the executive with the reference task table in virtual time (stand-in tasks)");
  cmd->add_option("--duration", opts->duration_s, "Simulated seconds to run")
      ->check(option_checks::finite_in(0.002, 86400.0))
      ->capture_default_str();
  cmd->add_option("--speed", opts->speed,
                  "Simulated seconds per wall second (0: as fast as possible)")
      ->check(option_checks::finite_in(0.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--seed", opts->seed, "Seed of the stand-in workloads' cost variation")
      ->check(option_checks::whole_in(0, UINT64_MAX))
      ->capture_default_str();
  cmd->add_flag("--inject-overruns", opts->inject_overruns,
                "Make every 97th release of each task overrun its budget (shows the policies)");
  cmd->add_flag("--json", opts->json, "One JSON document on stdout instead of the table");
  cmd->callback([opts, &exit_code] {
    try {
      exit_code = run_demo(*opts);
    } catch (const core::runtime::WiringError& e) {
      std::fprintf(stderr, "labmm exec-demo: %s\n", e.what());
      if (opts->json) print_json_error("configuration", e.what());
      exit_code = 2;  // a bad table is a configuration error
    }
  });
}

}  // namespace labmm::firmware
