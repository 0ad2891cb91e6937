#include "labmm/drivers/sim/ur_emulator/urscript_text.hpp"

namespace labmm::drivers::sim {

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

// Parentheses and brackets opened minus closed, outside string literals.
int paren_balance(std::string_view code) {
  int n = 0;
  bool in_str = false;
  for (char c : code) {
    if (c == '"') {
      in_str = !in_str;
    } else if (!in_str && (c == '(' || c == '[')) {
      ++n;
    } else if (!in_str && (c == ')' || c == ']')) {
      --n;
    }
  }
  return n;
}

// True if the line ends in a binary operator, a comma or `not`: the expression goes on.
bool ends_in_operator(std::string_view code) {
  if (code.empty()) {
    return false;
  }
  const char c = code.back();
  if (c == '+' || c == '-' || c == '*' || c == '/' || c == '%' || c == '=' || c == '<' ||
      c == '>' || c == ',' || c == '&' || c == '|' || c == '^') {
    return true;
  }
  for (std::string_view w : {"or", "and", "not", "xor"}) {
    if (code.size() >= w.size() && code.substr(code.size() - w.size()) == w &&
        (code.size() == w.size() || code[code.size() - w.size() - 1] == ' ' ||
         code[code.size() - w.size() - 1] == '\t' || code[code.size() - w.size() - 1] == ')')) {
      return true;
    }
  }
  return false;
}

}  // namespace labmm::drivers::sim
