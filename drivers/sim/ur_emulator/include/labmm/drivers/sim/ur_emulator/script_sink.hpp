#pragma once
// Where the primary / secondary servers deliver the URScript text they reassembled: one-line
// commands ("power on", "stop program", ...) and whole programs (def/sec ... end).
#include <string>
#include <string_view>

namespace labmm::drivers::sim {

class ScriptSink {
 public:
  virtual ~ScriptSink() = default;
  virtual void on_script_command(std::string_view line) = 0;
  virtual void on_program(std::string name, std::string text) = 0;
};

// Splits URScript text into commands and programs across arbitrary segment boundaries. A program
// starts at a top-level `def name():` or `sec name():` and ends at the `end` that closes it;
// blocks open at statements ending in ':' (if, while, for, thread, def, sec) and close at `end`.
// A statement continues on the next line while a parenthesis or bracket is open or when the
// line ends in an operator (`or`, `and`, `not`, `+`, `==`, `,` ...), as URScript reads it, so a
// condition split over several lines opens one block, not one per line.
class ScriptAssembler {
 public:
  // A statement longer than this is taken as it stands (runaway text, never a real program).
  static constexpr std::size_t kMaxStatementBytes = 1U << 16;

  explicit ScriptAssembler(ScriptSink& sink) : sink_(sink) {}
  void feed(std::string_view bytes);
  void reset() {
    line_.clear();
    program_.clear();
    statement_.clear();
    raw_.clear();
    parens_ = 0;
    depth_ = 0;
  }

 private:
  void on_physical_line(std::string_view line);
  void on_statement(std::string_view code, std::string_view raw);
  ScriptSink& sink_;
  std::string line_;
  std::string statement_;  // code of the statement so far (comments removed, lines joined)
  std::string raw_;        // its lines as sent
  int parens_ = 0;
  std::string program_;
  std::string name_;
  int depth_ = 0;
};

}  // namespace labmm::drivers::sim
