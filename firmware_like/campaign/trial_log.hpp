#pragma once
// trials.jsonl: one TrialRecord per line, appended and fsync'd as each trial ends, so a campaign
// killed at any moment loses at most the trials that were running. Reading tolerates exactly the
// damage an interruption can do: a last line without its newline (append() writes a line and
// its newline in one write(), so a cut write lacks the newline) is ignored, and cut off before
// the next append, so that trial is run again. A whole line that is not a valid record (not
// JSON, a missing key, a seed that does not match its index), the last one too, is damage: an
// error naming file:line, never skipped silently. An exclusive flock keeps two campaigns out of one
// file.
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "campaign/trial_record.hpp"

namespace labmm::firmware::campaign {

// The file cannot be used: bad content (names file:line) or in use by another campaign.
struct TrialLogError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct TrialLogContents {
  std::vector<TrialRecord> records;  // in file order
  bool torn_tail = false;            // a partial last line was found (and is ignored)
  std::uint64_t good_bytes = 0;      // length of the file up to the last whole record
};

// Reads a trials.jsonl (a missing file reads as empty). Throws TrialLogError.
TrialLogContents read_trial_log(const std::string& path);

class TrialLog {
 public:
  // Opens (creating) `path` for appending, locks it, reads what is there and cuts a torn tail.
  explicit TrialLog(const std::string& path);
  ~TrialLog();
  TrialLog(const TrialLog&) = delete;
  TrialLog& operator=(const TrialLog&) = delete;

  const TrialLogContents& contents() const { return contents_; }
  // One write() of the whole line, then fsync(): the record is on disk when this returns.
  void append(const TrialRecord& record);

 private:
  std::string path_;
  int fd_ = -1;
  TrialLogContents contents_;
};

// Writes records to `path` (replacing it) in one go, fsync'd: the merged log.
void write_trial_log(const std::string& path, const std::vector<TrialRecord>& records);

}  // namespace labmm::firmware::campaign
