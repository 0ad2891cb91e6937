#include "wiring/task_stats_report.hpp"

#include <string>

namespace labmm::firmware {

namespace rt = core::runtime;

namespace {
double ms(std::int64_t ns) {
  return static_cast<double>(ns) * 1e-6;
}
}  // namespace

nlohmann::json core_task_stats_json(const rt::TaskTable& table,
                                    std::span<const rt::CoreExecutive* const> cores) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t id = 0; id < table.size(); ++id) {
    const rt::TaskSpec& spec = table.spec(id);
    const auto c = static_cast<std::size_t>(spec.core);
    if (c >= cores.size() || cores[c] == nullptr) continue;
    const rt::TaskStatsEntry e = cores[c]->stats(id).snapshot(static_cast<std::uint16_t>(id),
                                                              table.analysed_response_ns(id));
    out.push_back({{"name", std::string(spec.name)},
                   {"core", spec.core},
                   {"runs", e.runs},
                   {"overruns", e.overruns},
                   {"deadline_misses", e.deadline_misses},
                   {"worst_response_ms", ms(e.worst_response_ns)},
                   {"p99_response_ms", ms(e.p99_response_ns)},
                   {"worst_exec_ms", ms(e.worst_exec_ns)},
                   {"analysed_response_ms", ms(e.analysed_response_ns)}});
  }
  return out;
}

void print_task_stats(std::FILE* out, const char* prefix, const nlohmann::json& tasks) {
  for (const nlohmann::json& t : tasks) {
    std::fprintf(out,
                 "%s: task %-10s (core %d): %llu runs, %llu overruns, %llu deadline misses, "
                 "worst %.2f ms, p99 %.2f ms (analysed %.2f ms)\n",
                 prefix, t["name"].get<std::string>().c_str(), t["core"].get<int>(),
                 static_cast<unsigned long long>(t["runs"].get<std::uint64_t>()),
                 static_cast<unsigned long long>(t["overruns"].get<std::uint64_t>()),
                 static_cast<unsigned long long>(t["deadline_misses"].get<std::uint64_t>()),
                 t["worst_response_ms"].get<double>(), t["p99_response_ms"].get<double>(),
                 t["analysed_response_ms"].get<double>());
  }
}

}  // namespace labmm::firmware
