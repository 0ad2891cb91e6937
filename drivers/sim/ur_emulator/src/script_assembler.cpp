#include "labmm/drivers/sim/ur_emulator/script_sink.hpp"

namespace labmm::drivers::sim {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) {
    s.remove_prefix(1);
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

bool starts_with_word(std::string_view s, std::string_view w) {
  return s.size() > w.size() && s.substr(0, w.size()) == w &&
         (s[w.size()] == ' ' || s[w.size()] == '\t');
}

// Strips a trailing '#' comment that is not inside a string literal.
std::string_view code_part(std::string_view s) {
  bool in_str = false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '"') {
      in_str = !in_str;
    } else if (s[i] == '#' && !in_str) {
      return trim(s.substr(0, i));
    }
  }
  return s;
}

}  // namespace

void ScriptAssembler::feed(std::string_view bytes) {
  for (char c : bytes) {
    if (c == '\n') {
      on_line(line_);
      line_.clear();
    } else if (line_.size() < (1U << 20)) {
      line_ += c;
    }
  }
}

void ScriptAssembler::on_line(std::string_view raw) {
  const std::string_view line = code_part(trim(raw));
  if (depth_ == 0) {
    if (line.empty()) {
      return;
    }
    if ((starts_with_word(line, "def") || starts_with_word(line, "sec")) && line.back() == ':') {
      const auto open = line.find('(');
      name_ = std::string(
          trim(line.substr(4, open == std::string_view::npos ? std::string_view::npos : open - 4)));
      program_.assign(raw);
      program_ += '\n';
      depth_ = 1;
      return;
    }
    sink_.on_script_command(line);
    return;
  }
  program_.append(raw);
  program_ += '\n';
  if (program_.size() > (1U << 22)) {
    reset();  // runaway program text: drop it, as the controller would reject it
    return;
  }
  if (line == "end") {
    if (--depth_ == 0) {
      sink_.on_program(std::move(name_), std::move(program_));
      program_.clear();
      name_.clear();
    }
  } else if (!line.empty() && line.back() == ':' && !starts_with_word(line, "elif") &&
             line != "else:" && line.substr(0, 4) != "else") {
    ++depth_;
  }
}

}  // namespace labmm::drivers::sim
