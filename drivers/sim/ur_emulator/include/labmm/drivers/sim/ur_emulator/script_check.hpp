#pragma once
// The syntax check a controller runs on a program before it starts it: a program that fails
// is not started, and the controller reports it on the primary port as a RUNTIME_EXCEPTION
// (line, column, text). Checked: statements read as URScript reads them (continuations inside
// parentheses or after an operator), parentheses, brackets and string literals closed within
// the statement, compound statements (if, elif, else, while, for, def, thread, sec) ending in
// ':', elif/else only inside an if, `end` only closing an open block, and the program closed.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace labmm::drivers::sim {

struct ScriptError {
  std::uint32_t line = 0;    // 1-based line of the program text (its `def` is line 1)
  std::uint32_t column = 0;  // 1-based column in that line
  std::string text;          // "syntax_error_on_line:<line>:<the line>"
};

std::optional<ScriptError> check_urscript(std::string_view program);

}  // namespace labmm::drivers::sim
