#include "labmm/drivers/sim/ur_emulator/external_control_params.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <map>

namespace labmm::drivers::sim {
namespace {

struct Cursor {
  std::string_view s;
  std::size_t i = 0;
  void ws() {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\n' || s[i] == '\r')) {
      ++i;
    }
  }
  bool eat(char c) {
    ws();
    if (i < s.size() && s[i] == c) {
      ++i;
      return true;
    }
    return false;
  }
  std::optional<std::string_view> str() {
    ws();
    if (i >= s.size() || s[i] != '"') {
      return std::nullopt;
    }
    // Host names and socket names are short: an unclosed quote costs a bounded look, so a
    // program of many `("` stays linear to read.
    const std::size_t end = s.substr(0, std::min(s.size(), i + 1 + 256)).find('"', i + 1);
    if (end == std::string_view::npos) {
      return std::nullopt;
    }
    auto v = s.substr(i + 1, end - i - 1);
    i = end + 1;
    return v;
  }
  std::optional<long> integer() {
    ws();
    std::size_t j = i;
    long v = 0;
    while (j < s.size() && s[j] >= '0' && s[j] <= '9' && j - i < 6) {
      v = v * 10 + (s[j] - '0');
      ++j;
    }
    if (j == i) {
      return std::nullopt;
    }
    i = j;
    return v;
  }
};

std::optional<double> number_at(std::string_view s, std::size_t pos) {
  while (pos < s.size() && (s[pos] == ' ' || s[pos] == '\t')) {
    ++pos;
  }
  std::size_t end = pos;
  while (end < s.size() &&
         (std::isdigit(static_cast<unsigned char>(s[end])) != 0 || s[end] == '.' || s[end] == '-' ||
          s[end] == 'e' || s[end] == 'E' || s[end] == '+')) {
    ++end;
  }
  if (end == pos || end - pos > 32) {
    return std::nullopt;
  }
  const std::string tok(s.substr(pos, end - pos));
  char* stop = nullptr;
  const double v = std::strtod(tok.c_str(), &stop);
  if (stop != tok.c_str() + tok.size()) {
    return std::nullopt;
  }
  return v;
}

std::string_view identifier_at(std::string_view s, std::size_t pos) {
  while (pos < s.size() && (s[pos] == ' ' || s[pos] == '\t')) {
    ++pos;
  }
  std::size_t end = pos;
  while (end < s.size() &&
         (std::isalnum(static_cast<unsigned char>(s[end])) != 0 || s[end] == '_')) {
    ++end;
  }
  return s.substr(pos, end - pos);
}

bool ident_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
}

// Every `name = <number>` assignment of the program (the first one of each name), found in one
// pass, so that resolving a keyword's variable is a lookup, not another scan of the program.
std::map<std::string_view, double> numeric_assignments(std::string_view prog) {
  std::map<std::string_view, double> out;
  for (std::size_t i = 0; i < prog.size();) {
    if (!ident_char(prog[i]) || (i > 0 && ident_char(prog[i - 1]))) {
      ++i;
      continue;
    }
    std::size_t end = i;
    while (end < prog.size() && ident_char(prog[end])) {
      ++end;
    }
    std::size_t p = end;
    while (p < prog.size() && prog[p] == ' ') {
      ++p;
    }
    if (p + 1 < prog.size() && prog[p] == '=' && prog[p + 1] != '=') {
      if (auto v = number_at(prog, p + 1)) {
        out.emplace(prog.substr(i, end - i), *v);
      }
    }
    i = end;
  }
  return out;
}

// The value of `key=<number>` or `key=<name>` where the program assigns `name = <number>`.
std::optional<double> keyword_value(std::string_view prog, std::string_view key,
                                    const std::map<std::string_view, double>& assigned) {
  std::size_t at = 0;
  while ((at = prog.find(key, at)) != std::string_view::npos) {
    const bool word_start = at == 0 || !ident_char(prog[at - 1]);
    std::size_t p = at + key.size();
    at = p;
    while (p < prog.size() && prog[p] == ' ') {
      ++p;
    }
    if (!word_start || p >= prog.size() || prog[p] != '=' ||
        (p + 1 < prog.size() && prog[p + 1] == '=')) {
      continue;
    }
    if (auto v = number_at(prog, p + 1)) {
      return v;
    }
    const auto name = identifier_at(prog, p + 1);
    if (const auto it = assigned.find(name); !name.empty() && it != assigned.end()) {
      return it->second;
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<ExternalControlParams> parse_external_control(std::string_view prog) {
  ExternalControlParams p;
  bool rev = false;
  bool traj = false;
  bool cmd = false;
  for (std::size_t open = prog.find('('); open != std::string_view::npos;
       open = prog.find('(', open + 1)) {
    Cursor c{prog, open + 1};
    const auto host = c.str();
    if (!host || !c.eat(',')) {
      continue;
    }
    const auto port = c.integer();
    if (!port || *port <= 0 || *port > 65535 || !c.eat(',')) {
      continue;
    }
    const auto name = c.str();
    if (!name || !c.eat(')')) {
      continue;
    }
    const auto port16 = static_cast<std::uint16_t>(*port);
    if (*name == "reverse_socket") {
      p.reverse_port = port16;
      rev = true;
    } else if (*name == "trajectory_socket") {
      p.trajectory_port = port16;
      traj = true;
    } else if (*name == "script_command_socket") {
      p.script_command_port = port16;
      cmd = true;
    } else {
      continue;
    }
    p.host = std::string(*host);
  }
  if (!rev || !traj || !cmd) {
    return std::nullopt;
  }
  const auto assigned = numeric_assignments(prog);
  if (auto v = keyword_value(prog, "lookahead_time", assigned)) {
    p.lookahead_s = *v;
  }
  if (auto v = keyword_value(prog, "gain", assigned)) {
    p.gain = *v;
  }
  if (auto v = keyword_value(prog, "t", assigned)) {
    if (*v > 0.0 && *v < 1.0) {
      p.steptime_s = *v;
    }
  }
  return p;
}

}  // namespace labmm::drivers::sim
