#include "labmm/drivers/sim/ur_emulator/script_check.hpp"

#include <vector>

#include "labmm/drivers/sim/ur_emulator/urscript_text.hpp"

namespace labmm::drivers::sim {
namespace {

enum class Block : std::uint8_t { kIf, kOther };

bool string_closed(std::string_view code) {
  bool in_str = false;
  for (char c : code) {
    in_str = c == '"' ? !in_str : in_str;
  }
  return !in_str;
}

bool opens_block(std::string_view s) {
  for (std::string_view w : {"if", "elif", "while", "for", "def", "thread", "sec"}) {
    if (starts_with_word(s, w) ||
        (s.substr(0, w.size()) == w && s.size() > w.size() && s[w.size()] == '(')) {
      return true;
    }
  }
  return s == "else" || s == "else:" || starts_with_word(s, "else");
}

ScriptError error_at(std::uint32_t line, std::string_view raw, std::uint32_t column) {
  std::string text = "syntax_error_on_line:" + std::to_string(line) + ":";
  text.append(raw.substr(0, 200));
  return {line, column == 0 ? 1 : column, std::move(text)};
}

}  // namespace

std::optional<ScriptError> check_urscript(std::string_view program) {
  std::vector<Block> blocks;
  std::string statement;
  std::uint32_t first_line = 0;
  std::string_view first_raw;
  int parens = 0;
  std::uint32_t line_no = 0;
  std::uint32_t last_line = 0;  // the last line with code
  bool closed = false;
  std::size_t pos = 0;
  while (pos <= program.size() && !closed) {
    const std::size_t nl = program.find('\n', pos);
    const std::string_view raw =
        program.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? program.size() + 1 : nl + 1;
    ++line_no;
    const std::string_view code = code_part(trim(raw));
    if (!statement.empty() && code == "end") {
      // An expression still open where its block ends.
      return error_at(first_line, first_raw, static_cast<std::uint32_t>(first_raw.size() + 1));
    }
    if (!code.empty()) {
      last_line = line_no;
    }
    if (statement.empty()) {
      if (code.empty()) {
        continue;
      }
      first_line = line_no;
      first_raw = raw;
    } else {
      statement += ' ';
    }
    statement.append(code);
    parens += paren_balance(code);
    if (parens < 0) {
      return error_at(line_no, raw, static_cast<std::uint32_t>(raw.find_last_of(")]") + 1));
    }
    if (parens > 0 || ends_in_operator(code)) {
      continue;  // the statement goes on
    }
    const std::string_view s = statement;
    if (!string_closed(s)) {
      return error_at(first_line, first_raw, static_cast<std::uint32_t>(first_raw.find('"') + 1));
    }
    if (s == "end") {
      if (blocks.empty()) {
        return error_at(first_line, first_raw, 1);
      }
      blocks.pop_back();
      closed = blocks.empty();
    } else if (opens_block(s)) {
      if (s.back() != ':') {
        return error_at(first_line, first_raw, static_cast<std::uint32_t>(first_raw.size() + 1));
      }
      const bool continues_if = starts_with_word(s, "elif") || s.substr(0, 4) == "else";
      if (continues_if) {
        if (blocks.empty() || blocks.back() != Block::kIf) {
          return error_at(first_line, first_raw, 1);
        }
      } else {
        blocks.push_back(starts_with_word(s, "if") || s.substr(0, 3) == "if(" ? Block::kIf
                                                                              : Block::kOther);
      }
    } else if (s.find("= =") != std::string_view::npos || s.front() == '=' || s.back() == ':') {
      return error_at(first_line, first_raw, 1);
    }
    statement.clear();
    parens = 0;
  }
  if (!statement.empty()) {
    return error_at(first_line, first_raw, static_cast<std::uint32_t>(first_raw.size() + 1));
  }
  if (!blocks.empty()) {
    return error_at(last_line, "end of program inside an open block", 1);
  }
  return std::nullopt;
}

}  // namespace labmm::drivers::sim
