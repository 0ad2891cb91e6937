#pragma once
// `labmm campaign submit`: a campaign as Slurm jobs. K shards become the tasks of `sbatch --array`
// jobs (task t of a chunk with offset o runs `labmm campaign --shard (o+t)/K` into
// OUT/shards/<o+t>), and one merge job, dependent on every chunk (`--dependency=afterok:...`),
// runs `labmm campaign --merge` of all K shard directories into OUT itself. The scripts, the
// campaign's identity and the job ids are kept in OUT/slurm/. Submitting the same campaign again
// submits only the shards whose trials are not all in their trials.jsonl (a re-run shard resumes
// from it) and a new merge.
//
// Array indices are capped by the cluster's MaxArraySize (the largest index is MaxArraySize-1,
// whatever the count), read from `scontrol show config`: shards past it go into further chunks
// whose tasks add the chunk's offset to SLURM_ARRAY_TASK_ID. A chunk that sbatch refuses stops
// the submission with its message (nothing is skipped silently).
//
// The Slurm tools are run through a CommandRunner (drivers/linux's run_process in the binary, a
// fake with canned outputs in the unit test).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "labmm/drivers/linux/process_runner.hpp"

namespace labmm::firmware::campaign {

using CommandRunner =
    std::function<drivers::linux::ProcessOutput(const std::vector<std::string>& argv)>;

struct SlurmOptions {
  // The campaign (as `labmm campaign` takes it).
  std::uint64_t trials = 0;
  std::uint64_t seed = 0;
  std::uint64_t shards = 0;
  std::string out_dir;   // absolute: the compute nodes run the scripts elsewhere
  std::string scenario;  // absolute path or empty
  std::optional<double> duration_s;
  double trial_timeout_s = 600.0;
  std::vector<std::string> child_command;  // hidden --child-command/--child-arg, passed on
  // The jobs.
  std::string labmm;  // the binary the tasks run (absolute; must be visible on the nodes)
  std::uint64_t cpus_per_task = 1;  // also each task's --jobs
  std::string partition;            // empty: the cluster's default
  std::string time_limit;           // sbatch --time, e.g. 01:00:00; empty: the partition's
  std::string mem;                  // sbatch --mem per task, e.g. 2G; empty: the cluster's
  std::uint64_t max_running = 0;    // the array's %N (per chunk); 0: no cap
  std::string job_name;             // default labmm-<seed>
  bool dry_run = false;             // write the scripts, submit nothing
  bool json = false;
};

// One `sbatch --array` job: shards offset + i for i in indices (each < MaxArraySize).
struct ArrayChunk {
  std::uint64_t offset = 0;
  std::vector<std::uint64_t> indices;  // ascending
};

// MaxArraySize from `scontrol show config` output ("MaxArraySize = 1001"). Throws
// std::runtime_error when the line is absent or not a number.
std::uint64_t parse_max_array_size(const std::string& scontrol_config);

// The shards (ascending) as chunks of indices 0..max_array_size-1, offset by multiples of
// max_array_size (so a chunk's shards are [offset, offset + max_array_size)).
std::vector<ArrayChunk> plan_chunks(const std::vector<std::uint64_t>& shards,
                                    std::uint64_t max_array_size);

// sbatch's --array value: ranges of consecutive indices ("0-4,7,9-10"), then "%N" for a cap.
std::string array_spec(const std::vector<std::uint64_t>& indices, std::uint64_t max_running);

// The job id from `sbatch --parsable` output ("123" or "123;cluster"); nullopt if none.
std::optional<std::string> parse_job_id(const std::string& sbatch_output);

// The batch scripts (bash; every path quoted).
std::string task_script(const SlurmOptions& o, const ArrayChunk& chunk, std::size_t chunk_number);
std::string merge_script(const SlurmOptions& o);

// OUT/shards/<shard>.
std::string shard_dir(const SlurmOptions& o, std::uint64_t shard);

// The shards (ascending) whose trials are not all recorded in their trials.jsonl.
std::vector<std::uint64_t> unfinished_shards(const SlurmOptions& o);

// Submits (or, with nothing left to do, says so). Returns the exit code: 0 submitted or
// complete, 1 a Slurm tool failed (the message names the chunk and quotes sbatch), 2 bad input.
// Throws CampaignInputError for bad input (the message names the argument).
int submit_campaign(const SlurmOptions& o, const CommandRunner& run);

}  // namespace labmm::firmware::campaign
