#include "campaign/slurm_submitter.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "campaign/campaign_runner.hpp"
#include "campaign/trial_log.hpp"
#include "campaign/trial_set.hpp"

namespace labmm::firmware::campaign {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// One word for bash: single-quoted, a quote inside as '\''.
std::string bash_word(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') {
      q += "'\\''";
    } else {
      q += c;
    }
  }
  return q + "'";
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string one_line(std::string s) {
  for (char& c : s) {
    if (c == '\n') c = ' ';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

std::string slurm_dir(const SlurmOptions& o) {
  return o.out_dir + "/slurm";
}

std::string job_name(const SlurmOptions& o) {
  return o.job_name.empty() ? "labmm-" + std::to_string(o.seed) : o.job_name;
}

// The #SBATCH lines both kinds of job share: where, how long, how much memory.
std::string resource_lines(const SlurmOptions& o) {
  std::string s;
  if (!o.partition.empty()) s += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.time_limit.empty()) s += "#SBATCH --time=" + o.time_limit + "\n";
  if (!o.mem.empty()) s += "#SBATCH --mem=" + o.mem + "\n";
  return s;
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error(path + ": cannot be written");
}

// What makes two submissions the same campaign (the shards' contents depend on all of it).
json identity(const SlurmOptions& o) {
  return {{"trials", o.trials},
          {"seed", o.seed},
          {"shards", o.shards},
          {"scenario", o.scenario},
          {"duration_s", o.duration_s ? json(*o.duration_s) : json(nullptr)}};
}

// A Slurm tool failed: the message on stderr (and, with --json, as the one document on stdout).
int failed(const SlurmOptions& o, const std::string& message) {
  std::fprintf(stderr, "labmm campaign submit: %s\n", message.c_str());
  if (o.json) {
    std::printf(
        "%s\n",
        json({{"ok", false}, {"error", {{"kind", "slurm"}, {"message", message}}}}).dump().c_str());
    std::fflush(stdout);
  }
  return 1;
}

// The job ids of the previous submission (OUT/slurm/jobs.json), if any.
json previous_jobs(const SlurmOptions& o) {
  std::ifstream in(slurm_dir(o) + "/jobs.json");
  if (!in) return json::object();
  json j = json::parse(in, nullptr, false);
  return j.is_object() ? j : json::object();
}

// Earlier jobs still in the queue: array jobs refuse a new submission (their shards would run
// twice); a pending merge whose arrays are gone can never run (afterok failed) and is cancelled.
// Returns 0 to go on, or an exit code.
int settle_previous_jobs(const SlurmOptions& o, const CommandRunner& run) {
  const json prev = previous_jobs(o);
  std::vector<std::string> arrays;
  for (const json& id : prev.value("array_jobs", json::array())) {
    if (id.is_string()) arrays.push_back(id.get<std::string>());
  }
  const std::string merge = prev.value("merge_job", std::string());
  std::string ids;
  for (const std::string& id : arrays) ids += (ids.empty() ? "" : ",") + id;
  if (!merge.empty()) ids += (ids.empty() ? "" : ",") + merge;
  if (ids.empty()) return 0;
  const auto q = run({"squeue", "--noheader", "--format=%F %T", "--jobs=" + ids});
  std::set<std::string> queued_arrays;
  std::string merge_state;
  if (q.ok()) {
    std::istringstream lines(q.out);
    for (std::string id, state; lines >> id >> state;) {
      if (id == merge) {
        merge_state = state;
      } else {
        queued_arrays.insert(id + " (" + state + ")");
      }
    }
  } else if (q.err.find("Invalid job id") == std::string::npos) {
    // Slurm answers "Invalid job id" for jobs it has already forgotten: none queued then.
    return failed(o, "squeue: " + one_line(q.describe()));
  }
  if (!queued_arrays.empty()) {
    std::string list;
    for (const std::string& a : queued_arrays) list += " " + a;
    return failed(o, "the last submission's array jobs are still queued or running:" + list +
                         "; wait for them or scancel them, then submit again");
  }
  if (merge_state == "RUNNING" || merge_state == "COMPLETING") {
    return failed(o, "the merge job " + merge + " is running; wait for it");
  }
  if (!merge_state.empty()) {
    const auto c = run({"scancel", merge});
    if (!c.ok()) {
      return failed(o, "scancel " + merge + ": " + one_line(c.describe()));
    }
    std::fprintf(stderr,
                 "labmm campaign submit: cancelled the last merge job %s (%s: its shards did "
                 "not all succeed)\n",
                 merge.c_str(), merge_state.c_str());
  }
  return 0;
}

// The merged summary in OUT, complete (no missing trials): nothing left to do.
bool merged_complete(const SlurmOptions& o) {
  std::ifstream in(o.out_dir + "/summary.json");
  if (!in) return false;
  const json s = json::parse(in, nullptr, false);
  return s.is_object() && s.contains("missing_trials") && s["missing_trials"].is_array() &&
         s["missing_trials"].empty() && s.value("trials", std::uint64_t{0}) == o.trials;
}

}  // namespace

std::uint64_t parse_max_array_size(const std::string& text) {
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    std::istringstream key(line.substr(0, eq));
    std::string name;
    key >> name;
    if (name != "MaxArraySize") continue;
    std::istringstream value(line.substr(eq + 1));
    std::uint64_t n = 0;
    std::string rest;
    if (!(value >> n) || (value >> rest)) {
      throw std::runtime_error("scontrol show config: MaxArraySize is not a number: '" + line +
                               "'");
    }
    return n;
  }
  throw std::runtime_error("scontrol show config: no MaxArraySize line");
}

std::vector<ArrayChunk> plan_chunks(const std::vector<std::uint64_t>& shards,
                                    std::uint64_t max_array_size) {
  if (max_array_size == 0) throw std::runtime_error("MaxArraySize is 0: arrays are disabled");
  std::vector<ArrayChunk> chunks;
  for (std::uint64_t s : shards) {
    const std::uint64_t offset = s / max_array_size * max_array_size;
    if (chunks.empty() || chunks.back().offset != offset) chunks.push_back({offset, {}});
    chunks.back().indices.push_back(s - offset);
  }
  return chunks;
}

std::string array_spec(const std::vector<std::uint64_t>& indices, std::uint64_t max_running) {
  std::string spec;
  for (std::size_t i = 0; i < indices.size();) {
    std::size_t j = i;
    while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1) ++j;
    if (!spec.empty()) spec += ",";
    spec += std::to_string(indices[i]);
    if (j > i) spec.append("-").append(std::to_string(indices[j]));
    i = j + 1;
  }
  if (max_running > 0) spec.append("%").append(std::to_string(max_running));
  return spec;
}

std::optional<std::string> parse_job_id(const std::string& out) {
  std::string id;
  for (char c : out) {
    if (c >= '0' && c <= '9') {
      id += c;
    } else {
      break;
    }
  }
  if (id.empty()) return std::nullopt;
  return id;
}

std::string shard_dir(const SlurmOptions& o, std::uint64_t shard) {
  return o.out_dir + "/shards/" + std::to_string(shard);
}

std::string task_script(const SlurmOptions& o, const ArrayChunk& chunk, std::size_t number_) {
  std::string s = "#!/bin/bash\n";
  s += "# labmm campaign seed " + std::to_string(o.seed) + ", " + std::to_string(o.trials) +
       " trials in " + std::to_string(o.shards) + " shards: array chunk " +
       std::to_string(number_) + ", shard = " + std::to_string(chunk.offset) +
       " + SLURM_ARRAY_TASK_ID. Written by `labmm campaign submit`.\n";
  s += "#SBATCH --job-name=" + job_name(o) + "\n";
  s += "#SBATCH --array=" + array_spec(chunk.indices, o.max_running) + "\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(o.cpus_per_task) + "\n";
  s += "#SBATCH --output=" + slurm_dir(o) + "/logs/array-%A_%a.log\n";
  s += resource_lines(o);
  s += "set -eu\n";
  s += "shard=$((SLURM_ARRAY_TASK_ID + " + std::to_string(chunk.offset) + "))\n";
  s += "echo \"labmm campaign submit: shard $shard of " + std::to_string(o.shards) +
       " on $(hostname)\"\n";
  s += "exec " + bash_word(o.labmm) + " campaign --trials " + std::to_string(o.trials) +
       " --seed " + std::to_string(o.seed) + " --jobs " + std::to_string(o.cpus_per_task) +
       " --shard \"$shard/" + std::to_string(o.shards) + "\" --out " +
       bash_word(o.out_dir + "/shards/") + "\"$shard\"";
  if (!o.scenario.empty()) s += " --scenario " + bash_word(o.scenario);
  if (o.duration_s) s += " --duration " + number(*o.duration_s);
  s += " --trial-timeout " + number(o.trial_timeout_s);
  if (!o.child_command.empty()) {
    s += " --child-command " + bash_word(o.child_command.front());
    for (std::size_t i = 1; i < o.child_command.size(); ++i) {
      s.append(" ").append(bash_word(std::string("--child-arg=").append(o.child_command[i])));
    }
  }
  return s + "\n";
}

std::string merge_script(const SlurmOptions& o) {
  std::string s = "#!/bin/bash\n";
  s += "# labmm campaign seed " + std::to_string(o.seed) + ": merge of the " +
       std::to_string(o.shards) + " shards into " + o.out_dir +
       ". Written by `labmm campaign submit`.\n";
  s += "#SBATCH --job-name=" + job_name(o) + "-merge\n";
  s += "#SBATCH --cpus-per-task=1\n";
  s += "#SBATCH --output=" + slurm_dir(o) + "/logs/merge-%j.log\n";
  s += resource_lines(o);
  s += "set -eu\n";
  s += "dirs=()\n";
  s += "for ((i = 0; i < " + std::to_string(o.shards) + "; ++i)); do dirs+=(" +
       bash_word(o.out_dir + "/shards/") + "\"$i\"); done\n";
  s += "exec " + bash_word(o.labmm) + " campaign --merge \"${dirs[@]}\" --trials " +
       std::to_string(o.trials) + " --out " + bash_word(o.out_dir) + "\n";
  return s;
}

std::vector<std::uint64_t> unfinished_shards(const SlurmOptions& o) {
  std::vector<std::uint64_t> missing;
  const std::string scenario = o.scenario.empty() ? "default" : o.scenario;
  for (std::uint64_t k = 0; k < o.shards; ++k) {
    const std::string path = shard_dir(o, k) + "/trials.jsonl";
    TrialLogContents log;
    try {
      log = read_trial_log(path);
    } catch (const TrialLogError& e) {
      throw CampaignInputError(std::string("--out: ") + e.what());
    }
    std::set<std::uint64_t> have;
    for (const TrialRecord& r : log.records) {
      if (r.campaign_seed != o.seed || r.scenario != scenario) {
        throw CampaignInputError("--out: " + path + " holds trials of another campaign (seed " +
                                 std::to_string(r.campaign_seed) + ", scenario " + r.scenario +
                                 ")");
      }
      have.insert(r.trial);
    }
    for (std::uint64_t i : shard_trials(o.trials, Shard{k, o.shards})) {
      if (!have.count(i)) {
        missing.push_back(k);
        break;
      }
    }
  }
  return missing;
}

int submit_campaign(const SlurmOptions& o, const CommandRunner& run) {
  if (o.trials == 0) throw CampaignInputError("--trials: must be at least 1");
  if (o.shards == 0) throw CampaignInputError("--shards: must be at least 1");
  if (o.shards > o.trials) {
    throw CampaignInputError("--shards: " + std::to_string(o.shards) + " shards for " +
                             std::to_string(o.trials) + " trials would leave shards empty");
  }
  if (o.cpus_per_task == 0) throw CampaignInputError("--cpus-per-task: must be at least 1");
  // #SBATCH lines take no quoting, and sbatch expands % in --output.
  if (o.out_dir.find_first_of(" \t\n%'\"\\") != std::string::npos) {
    throw CampaignInputError("--out: '" + o.out_dir +
                             "' holds a space, quote, backslash or %, which #SBATCH lines cannot");
  }
  std::error_code ec;
  for (const std::string& d : {slurm_dir(o) + "/logs", o.out_dir + "/shards"}) {
    fs::create_directories(d, ec);
    if (ec) throw CampaignInputError("--out: cannot create '" + d + "': " + ec.message());
  }
  const std::string identity_path = slurm_dir(o) + "/campaign.json";
  const json id = identity(o);
  if (std::ifstream in(identity_path); in) {
    const json before = json::parse(in, nullptr, false);
    if (before != id) {
      throw CampaignInputError("--out: " + o.out_dir + " holds another campaign (" +
                               (before.is_discarded() ? "unreadable" : before.dump()) +
                               "); use another --out");
    }
  } else {
    write_text(identity_path, id.dump(2) + "\n");
  }

  const std::vector<std::uint64_t> todo = unfinished_shards(o);
  const bool merge_only = todo.empty();
  if (merge_only && merged_complete(o)) {
    if (o.json) {
      std::printf("%s\n", json({{"ok", true},
                                {"complete", true},
                                {"out_dir", o.out_dir},
                                {"submitted_shards", json::array()}})
                              .dump()
                              .c_str());
    } else {
      std::printf("campaign complete: %s/summary.json; nothing to submit\n", o.out_dir.c_str());
    }
    return 0;
  }
  if (const int rc = settle_previous_jobs(o, run); rc != 0) return rc;

  const auto config = run({"scontrol", "show", "config"});
  if (!config.ok()) {
    return failed(o, "scontrol show config: " + one_line(config.describe()));
  }
  std::uint64_t max_array_size = 0;
  std::vector<ArrayChunk> chunks;
  try {
    max_array_size = parse_max_array_size(config.out);
    chunks = plan_chunks(todo, max_array_size);
  } catch (const std::runtime_error& e) {
    return failed(o, e.what());
  }

  json jobs = {{"array_jobs", json::array()}, {"merge_job", ""}};
  json chunk_docs = json::array();
  const auto save_jobs = [&] { write_text(slurm_dir(o) + "/jobs.json", jobs.dump(2) + "\n"); };
  for (std::size_t c = 0; c < chunks.size(); ++c) {
    const std::string script = slurm_dir(o) + "/array-" + std::to_string(c) + ".sbatch";
    write_text(script, task_script(o, chunks[c], c));
    const auto sb = run({"sbatch", "--parsable", script});
    const auto job = sb.ok() ? parse_job_id(sb.out) : std::nullopt;
    if (!job) {
      const std::string spec = array_spec(chunks[c].indices, o.max_running);
      std::string message =
          "chunk " + std::to_string(c) + " (shards " + std::to_string(chunks[c].offset) + " + [" +
          spec + "], --array=" + spec + ") refused by sbatch: " +
          (sb.ok() ? "no job id in '" + one_line(sb.out) + "'" : one_line(sb.describe()));
      if (c > 0) {
        message += "; chunks 0.." + std::to_string(c - 1) + " were submitted (" +
                   jobs["array_jobs"].dump() +
                   "), no merge job: submit again once they are done to run the rest";
      }
      save_jobs();
      return failed(o, message);
    }
    jobs["array_jobs"].push_back(*job);
    chunk_docs.push_back({{"job_id", *job},
                          {"offset", chunks[c].offset},
                          {"array", array_spec(chunks[c].indices, o.max_running)},
                          {"script", script}});
  }

  const std::string merge_path = slurm_dir(o) + "/merge.sbatch";
  write_text(merge_path, merge_script(o));
  std::vector<std::string> merge_argv = {"sbatch", "--parsable"};
  if (!jobs["array_jobs"].empty()) {
    std::string dep = "--dependency=afterok";
    for (const json& j : jobs["array_jobs"]) dep += ":" + j.get<std::string>();
    merge_argv.push_back(dep);
  }
  merge_argv.push_back(merge_path);
  const auto mb = run(merge_argv);
  const auto merge_job = mb.ok() ? parse_job_id(mb.out) : std::nullopt;
  if (!merge_job) {
    save_jobs();
    return failed(
        o, "the merge job was refused by sbatch: " +
               (mb.ok() ? "no job id in '" + one_line(mb.out) + "'" : one_line(mb.describe())));
  }
  jobs["merge_job"] = *merge_job;
  save_jobs();

  if (o.json) {
    std::printf("%s\n", json({{"ok", true},
                              {"complete", false},
                              {"out_dir", o.out_dir},
                              {"max_array_size", max_array_size},
                              {"submitted_shards", todo},
                              {"array_jobs", chunk_docs},
                              {"merge_job", *merge_job}})
                            .dump()
                            .c_str());
  } else {
    std::printf("submitted %zu of %llu shards in %zu array job(s)", todo.size(),
                static_cast<unsigned long long>(o.shards), chunks.size());
    for (const json& c : chunk_docs) {
      std::printf(" %s[%s]", c["job_id"].get<std::string>().c_str(),
                  c["array"].get<std::string>().c_str());
    }
    std::printf("; merge job %s into %s (MaxArraySize %llu)\n", merge_job->c_str(),
                o.out_dir.c_str(), static_cast<unsigned long long>(max_array_size));
  }
  std::fflush(stdout);
  return 0;
}

}  // namespace labmm::firmware::campaign
