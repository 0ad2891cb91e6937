#include "campaign/trial_log.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace labmm::firmware::campaign {

namespace {

std::string errno_text() {
  return std::strerror(errno);
}

void write_all(int fd, const std::string& text, const std::string& path) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw TrialLogError(path + ": write failed: " + errno_text());
    }
    done += static_cast<std::size_t>(n);
  }
}

TrialLogContents parse_log(const std::string& text, const std::string& path) {
  TrialLogContents out;
  std::size_t pos = 0;
  std::uint64_t line_no = 0;
  while (pos < text.size()) {
    ++line_no;
    const std::size_t nl = text.find('\n', pos);
    // Only a line without its newline is torn: append() writes the line and its newline in one
    // write(), so an interrupted write loses the end of the line, newline included. A whole
    // line that is not a valid record is damage, wherever it is.
    const bool last = nl == std::string::npos;
    const std::string line =
        text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
    std::string error;
    std::optional<TrialRecord> rec;
    if (nl != std::string::npos) {
      const auto j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
      if (!j.is_discarded())
        rec = TrialRecord::from_json(j, error);
      else
        error = "not JSON";
    }
    if (!rec) {
      if (last) {  // the write an interruption cut short: ignored, and redone
        out.torn_tail = true;
        break;
      }
      throw TrialLogError(path + ":" + std::to_string(line_no) + ": " +
                          (error.empty() ? "not a record" : error));
    }
    out.records.push_back(std::move(*rec));
    pos = nl + 1;
    out.good_bytes = pos;
  }
  return out;
}

}  // namespace

TrialLogContents read_trial_log(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (::access(path.c_str(), F_OK) != 0) return {};
    throw TrialLogError(path + ": cannot be read");
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_log(ss.str(), path);
}

TrialLog::TrialLog(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw TrialLogError(path + ": cannot be opened: " + errno_text());
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
    throw TrialLogError(path + ": in use by another campaign (locked)");
  }
  // The destructor does not run when the constructor throws: close (and unlock) here.
  try {
    contents_ = read_trial_log(path);
    if (contents_.torn_tail) {
      if (::ftruncate(fd_, static_cast<off_t>(contents_.good_bytes)) != 0) {
        throw TrialLogError(path + ": cannot cut the torn last line: " + errno_text());
      }
      ::fsync(fd_);
    }
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
}

TrialLog::~TrialLog() {
  if (fd_ >= 0) ::close(fd_);  // also releases the lock
}

void TrialLog::append(const TrialRecord& record) {
  write_all(fd_, record.to_json().dump() + "\n", path_);
  if (::fsync(fd_) != 0) throw TrialLogError(path_ + ": fsync failed: " + errno_text());
}

void write_trial_log(const std::string& path, const std::vector<TrialRecord>& records) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw TrialLogError(tmp + ": cannot be created: " + errno_text());
  std::string text;
  for (const TrialRecord& r : records) text += r.to_json().dump() + "\n";
  try {
    write_all(fd, text, tmp);
  } catch (...) {
    ::close(fd);
    throw;
  }
  const bool synced = ::fsync(fd) == 0;
  ::close(fd);
  // rename() is atomic: a reader sees the old file or the whole new one.
  if (!synced || std::rename(tmp.c_str(), path.c_str()) != 0) {
    throw TrialLogError(path + ": cannot be written: " + errno_text());
  }
}

}  // namespace labmm::firmware::campaign
