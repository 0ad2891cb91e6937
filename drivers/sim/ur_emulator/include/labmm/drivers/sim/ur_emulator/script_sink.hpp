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
// blocks open at lines ending in ':' (if, while, thread, def, sec) and close at `end`.
class ScriptAssembler {
 public:
  explicit ScriptAssembler(ScriptSink& sink) : sink_(sink) {}
  void feed(std::string_view bytes);
  void reset() {
    line_.clear();
    program_.clear();
    depth_ = 0;
  }

 private:
  void on_line(std::string_view line);
  ScriptSink& sink_;
  std::string line_;
  std::string program_;
  std::string name_;
  int depth_ = 0;
};

}  // namespace labmm::drivers::sim
