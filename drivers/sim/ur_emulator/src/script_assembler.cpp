#include "labmm/drivers/sim/ur_emulator/script_sink.hpp"
#include "labmm/drivers/sim/ur_emulator/urscript_text.hpp"

namespace labmm::drivers::sim {

void ScriptAssembler::feed(std::string_view bytes) {
  for (char c : bytes) {
    if (c == '\n') {
      on_physical_line(line_);
      line_.clear();
    } else if (line_.size() < kMaxStatementBytes) {
      line_ += c;
    }
  }
}

void ScriptAssembler::on_physical_line(std::string_view raw) {
  const std::string_view code = code_part(trim(raw));
  if (!statement_.empty() && code == "end") {
    // `end` never continues an expression: the open statement is broken (the syntax check
    // reports it) and the block still closes here.
    on_statement(statement_, raw_);
    statement_.clear();
    raw_.clear();
    parens_ = 0;
  }
  if (!statement_.empty()) {
    statement_ += ' ';
  }
  statement_.append(code);
  raw_.append(raw);
  raw_ += '\n';
  parens_ += paren_balance(code);
  const bool goes_on = (parens_ > 0 || ends_in_operator(code)) &&
                       statement_.size() < kMaxStatementBytes && raw_.size() < kMaxStatementBytes;
  if (goes_on) {
    return;
  }
  on_statement(statement_, raw_);
  statement_.clear();
  raw_.clear();
  parens_ = 0;
}

void ScriptAssembler::on_statement(std::string_view line, std::string_view raw) {
  if (depth_ == 0) {
    if (line.empty()) {
      return;
    }
    if ((starts_with_word(line, "def") || starts_with_word(line, "sec")) && line.back() == ':') {
      const auto open = line.find('(');
      name_ = std::string(
          trim(line.substr(4, open == std::string_view::npos ? std::string_view::npos : open - 4)));
      program_.assign(raw);
      depth_ = 1;
      return;
    }
    sink_.on_script_command(line);
    return;
  }
  program_.append(raw);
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
