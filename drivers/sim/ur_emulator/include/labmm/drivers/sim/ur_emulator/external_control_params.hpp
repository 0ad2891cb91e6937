#pragma once
// What the emulator reads from an external-control program: the three sockets it opens (host,
// port, socket name — through socket_open itself or any wrapper with the same three arguments)
// and the servo parameters (step time, servoj lookahead and gain). Recognising these is all the
// "interpretation" the emulator does; it then behaves as that program does.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace labmm::drivers::sim {

struct ExternalControlParams {
  std::string host;
  std::uint16_t reverse_port = 0;
  std::uint16_t trajectory_port = 0;
  std::uint16_t script_command_port = 0;
  double steptime_s = 0.002;
  double lookahead_s = 0.03;
  double gain = 2000.0;
};

// nullopt unless the program opens all three sockets.
std::optional<ExternalControlParams> parse_external_control(std::string_view program);

}  // namespace labmm::drivers::sim
