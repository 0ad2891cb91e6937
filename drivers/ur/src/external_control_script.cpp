#include "labmm/drivers/ur/external_control_script.hpp"

#include <cstdio>
#include <string_view>

namespace labmm::drivers::ur {
namespace {

// Written for labmm. Threads: the main loop reads the reverse socket with the per-message
// timeout (the keepalive) and a servo thread runs servoj every step, extrapolating when no new
// setpoint arrived. Placeholders are {{NAME}}.
constexpr std::string_view kTemplate = R"URS(def externalControl():
  # labmm external control: the PC streams 32-byte commands on the reverse socket.
  MULT_JOINTSTATE = 1000000.0
  MODE_STOPPED = -2
  MODE_UNINITIALIZED = -1
  MODE_IDLE = 0
  MODE_SERVOJ = 1
  MODE_SPEEDJ = 2
  MODE_FORWARD = 3
  steptime = {{STEPTIME}}
  servo_lookahead = {{LOOKAHEAD}}
  servo_gain = {{GAIN}}
  max_setpoint_speed = 20.0
  global cmd_q = get_actual_joint_positions()
  global cmd_qd = [0, 0, 0, 0, 0, 0]
  global fresh = False
  global control_mode = MODE_UNINITIALIZED
  def connect_socket_with_retry(host, port, name):
    attempt = 0
    while attempt < 5:
      if socket_open(host, port, name):
        return True
      end
      attempt = attempt + 1
      sleep(0.2)
    end
    popup(str_cat("labmm: cannot connect to the PC on ", name), error=True, blocking=False)
    return False
  end
  def to_joints(p, first):
    return [p[first] / MULT_JOINTSTATE, p[first + 1] / MULT_JOINTSTATE, p[first + 2] / MULT_JOINTSTATE, p[first + 3] / MULT_JOINTSTATE, p[first + 4] / MULT_JOINTSTATE, p[first + 5] / MULT_JOINTSTATE]
  end
  thread servo_thread():
    q = get_actual_joint_positions()
    while control_mode == MODE_SERVOJ:
      if fresh:
        q = cmd_q
        fresh = False
      else:
        q = [q[0] + cmd_qd[0] * steptime, q[1] + cmd_qd[1] * steptime, q[2] + cmd_qd[2] * steptime, q[3] + cmd_qd[3] * steptime, q[4] + cmd_qd[4] * steptime, q[5] + cmd_qd[5] * steptime]
      end
      servoj(q, t=steptime, lookahead_time=servo_lookahead, gain=servo_gain)
    end
  end
  if not connect_socket_with_retry("{{HOST}}", {{TRAJECTORY_PORT}}, "trajectory_socket"):
    halt
  end
  if not connect_socket_with_retry("{{HOST}}", {{SCRIPT_COMMAND_PORT}}, "script_command_socket"):
    halt
  end
  if not connect_socket_with_retry("{{HOST}}", {{REVERSE_PORT}}, "reverse_socket"):
    halt
  end
  servo = 0
  read_timeout = 0
  while control_mode != MODE_STOPPED:
    params = socket_read_binary_integer(8, "reverse_socket", read_timeout)
    if params[0] > 0:
      mode = params[8]
      read_timeout = params[1] / 1000.0
      if mode == MODE_SERVOJ or mode == MODE_SPEEDJ:
        read_timeout = max(steptime, min(read_timeout, 0.2))
      end
      if mode == MODE_SERVOJ:
        q_new = to_joints(params, 2)
        if norm(q_new - cmd_q) / steptime > max_setpoint_speed and control_mode == MODE_SERVOJ:
          popup("labmm: setpoint ignored, it implies more than 20 rad/s", warning=True, blocking=False)
        else:
          cmd_qd = (q_new - cmd_q) / steptime
          cmd_q = q_new
          fresh = True
          if control_mode != MODE_SERVOJ:
            control_mode = MODE_SERVOJ
            cmd_qd = [0, 0, 0, 0, 0, 0]
            servo = run servo_thread()
          end
        end
      elif mode == MODE_SPEEDJ:
        if control_mode == MODE_SERVOJ:
          control_mode = MODE_SPEEDJ
          join servo
        end
        control_mode = MODE_SPEEDJ
        speedj(to_joints(params, 2), 40, steptime)
      elif mode == MODE_IDLE:
        if control_mode == MODE_SERVOJ:
          control_mode = MODE_IDLE
          join servo
        end
        control_mode = MODE_IDLE
        stopj(4.0)
      elif mode == MODE_STOPPED:
        control_mode = MODE_STOPPED
      end
    else:
      textmsg("Socket timed out waiting for command on reverse_socket")
      control_mode = MODE_STOPPED
      stopj(4.0)
      halt
    end
  end
  stopj(4.0)
  socket_close("reverse_socket")
  socket_close("trajectory_socket")
  socket_close("script_command_socket")
end
)URS";

void replace_all(std::string& s, std::string_view key, const std::string& value) {
  for (std::size_t at = s.find(key); at != std::string::npos; at = s.find(key, at + value.size())) {
    s.replace(at, key.size(), value);
  }
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

std::string external_control_program(const ExternalControlScriptParams& p) {
  std::string s(kTemplate);
  replace_all(s, "{{HOST}}", p.pc_host);
  replace_all(s, "{{REVERSE_PORT}}", std::to_string(p.reverse_port));
  replace_all(s, "{{TRAJECTORY_PORT}}", std::to_string(p.trajectory_port));
  replace_all(s, "{{SCRIPT_COMMAND_PORT}}", std::to_string(p.script_command_port));
  replace_all(s, "{{STEPTIME}}", number(p.steptime_s));
  replace_all(s, "{{LOOKAHEAD}}", number(p.servoj_lookahead_s));
  replace_all(s, "{{GAIN}}", number(p.servoj_gain));
  return s;
}

std::string headless_upload(const ExternalControlScriptParams& p) {
  return "stop program\n" + external_control_program(p);
}

}  // namespace labmm::drivers::ur
