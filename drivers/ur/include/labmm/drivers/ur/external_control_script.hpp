#pragma once
// labmm's own external-control URScript program. The template is filled in with the PC's
// address, the three ports, the step time, and the servoj lookahead and gain; it is sent over
// the primary interface (headless: "stop program" + "def externalControl(): ... end") or served
// on the script-sender port (URCap workflow).
#include <cstdint>
#include <string>

namespace labmm::drivers::ur {

struct ExternalControlScriptParams {
  std::string pc_host = "127.0.0.1";
  std::uint16_t reverse_port = 50001;
  std::uint16_t trajectory_port = 50003;
  std::uint16_t script_command_port = 50004;
  double steptime_s = 0.002;
  double servoj_lookahead_s = 0.03;
  double servoj_gain = 2000.0;
};

// The program `def externalControl(): ... end` with every placeholder filled in.
std::string external_control_program(const ExternalControlScriptParams& p);
// What the headless mode sends on the primary interface.
std::string headless_upload(const ExternalControlScriptParams& p);

}  // namespace labmm::drivers::ur
