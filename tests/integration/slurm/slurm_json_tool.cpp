// The Slurm test's JSON reader (the test is a bash script, and neither jq nor python is a
// dependency of labmm):
//   slurm_json_tool get FILE POINTER       prints the value at the JSON pointer (a string raw)
//   slurm_json_tool same-summary MERGED LOCAL
//       exit 0 when the merged summary.json of a sharded campaign holds every figure of the
//       single-machine summary.json with the same value, field for field. Left out: what is
//       measured rather than computed from the trials (wall times, peak memory) and what names
//       the run rather than the campaign (session, shard, trial_count_requested on the local
//       side; merged_from and an empty missing_trials on the merged side). Each difference is
//       printed; a merged key the local summary lacks is a difference too.
#include <cstdio>
#include <fstream>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

namespace {

using nlohmann::json;

json load(const char* path) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "slurm_json_tool: cannot read %s\n", path);
    std::exit(2);
  }
  json j = json::parse(in, nullptr, false);
  if (j.is_discarded()) {
    std::fprintf(stderr, "slurm_json_tool: %s is not JSON\n", path);
    std::exit(2);
  }
  return j;
}

int same_summary(const json& merged, const json& local) {
  const std::set<std::string> measured = {"trial_wall_time_s_mean", "trial_peak_rss_mb_max",
                                          "trial_peak_rss_mb_p95"};
  const std::set<std::string> local_only = {"session", "shard", "trial_count_requested"};
  const std::set<std::string> merged_only = {"merged_from", "missing_trials"};
  int differences = 0;
  std::size_t compared = 0;
  for (const auto& [key, value] : local.items()) {
    if (measured.count(key) || local_only.count(key)) continue;
    ++compared;
    if (!merged.contains(key)) {
      std::printf("%s: missing from the merged summary\n", key.c_str());
      ++differences;
    } else if (merged[key] != value) {
      std::printf("%s: merged %s, local %s\n", key.c_str(), merged[key].dump().c_str(),
                  value.dump().c_str());
      ++differences;
    }
  }
  for (const auto& [key, value] : merged.items()) {
    if (measured.count(key) || merged_only.count(key)) continue;
    if (!local.contains(key)) {
      std::printf("%s: only in the merged summary\n", key.c_str());
      ++differences;
    }
  }
  if (!merged.contains("missing_trials") || merged["missing_trials"] != json::array()) {
    std::printf("missing_trials: %s (want [])\n",
                merged.value("missing_trials", json()).dump().c_str());
    ++differences;
  }
  std::printf("%zu fields compared, %d differ\n", compared, differences);
  return differences == 0 && compared > 10 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "";
  if (what == "get" && argc == 4) {
    const json j = load(argv[2]);
    const json::json_pointer p(argv[3]);
    if (!j.contains(p)) {
      std::fprintf(stderr, "slurm_json_tool: %s has no %s\n", argv[2], argv[3]);
      return 1;
    }
    const json& v = j.at(p);
    std::printf("%s\n", v.is_string() ? v.get<std::string>().c_str() : v.dump().c_str());
    return 0;
  }
  if (what == "same-summary" && argc == 4) return same_summary(load(argv[2]), load(argv[3]));
  std::fprintf(stderr, "usage: slurm_json_tool get FILE POINTER | same-summary MERGED LOCAL\n");
  return 2;
}
