#include "labmm/drivers/sim/hande/simulated_hande.hpp"

#include <algorithm>

#include "labmm/drivers/gripper/hande_faults.hpp"

namespace labmm::drivers::sim {

namespace g = gripper;

namespace {

constexpr double kEpsM = 1e-9;

bool in_block(std::uint16_t address, std::size_t count, std::uint16_t base) {
  return count >= 1 && address >= base &&
         static_cast<std::size_t>(address) + count <= std::size_t{base} + g::kBlockRegisters;
}

std::uint8_t exception(g::ModbusException e) {
  return static_cast<std::uint8_t>(e);
}

}  // namespace

SimulatedHande::SimulatedHande(const SimulatedHandeConfig& config)
    : config_(config),
      opening_m_(std::clamp(config.initial_opening_m, 0.0, config.hande.stroke_m)),
      target_m_(opening_m_) {}

std::uint8_t SimulatedHande::read_registers(std::uint16_t address, std::uint16_t count,
                                            std::span<std::uint16_t> out, std::int64_t now_ns) {
  step(now_ns);
  if (count > out.size()) return exception(g::ModbusException::kIllegalDataValue);
  const g::RegisterBlock* block = nullptr;
  g::RegisterBlock status_regs{};
  std::uint16_t base = 0;
  if (in_block(address, count, g::kStatusAddress)) {
    status_regs = g::encode_status(status());
    block = &status_regs;
    base = g::kStatusAddress;
  } else if (in_block(address, count, g::kCommandAddress)) {
    block = &command_regs_;  // the output registers read back as written
    base = g::kCommandAddress;
  } else {
    return exception(g::ModbusException::kIllegalDataAddress);
  }
  for (std::uint16_t i = 0; i < count; ++i) out[i] = (*block)[address - base + i];
  return 0;
}

std::uint8_t SimulatedHande::write_registers(std::uint16_t address,
                                             std::span<const std::uint16_t> values,
                                             std::int64_t now_ns) {
  step(now_ns);
  if (!in_block(address, values.size(), g::kCommandAddress)) {
    return exception(g::ModbusException::kIllegalDataAddress);
  }
  g::RegisterBlock next = command_regs_;
  for (std::size_t i = 0; i < values.size(); ++i)
    next[address - g::kCommandAddress + i] = values[i];
  command_regs_ = next;
  apply_command(g::decode_command(next), now_ns);
  return 0;
}

void SimulatedHande::apply_command(const g::HandeCommand& next, std::int64_t now_ns) {
  const g::HandeCommand prev = command_;
  command_ = next;
  if (gflt_ == g::kFaultCommunication) gflt_ = 0;  // any valid command clears it
  if (!next.activate) {
    // Reset: the gripper stops and forgets its activation. Major faults stay until the rising
    // edge of rACT; the minor "activate first" faults go.
    sta_ = g::kStaReset;
    moving_ = false;
    motion_pending_ = false;
    obj_ = 0;
    if (!g::is_major_fault(gflt_) && gflt_ != g::kFaultTemperature) gflt_ = 0;
    return;
  }
  if (!prev.activate) {
    // Rising edge of rACT: clears every fault except an unresolved temperature one, and runs
    // the activation (the fingers travel to find their limits; they end fully open).
    if (gflt_ != g::kFaultTemperature) gflt_ = 0;
    sta_ = g::kStaActivating;
    activation_done_ns_ = now_ns + config_.activation_duration_ns;
    moving_ = false;
    obj_ = 0;
  }
  if (!next.go_to) {
    moving_ = false;
    motion_pending_ = false;
    return;
  }
  if (g::is_major_fault(gflt_) || gflt_ == g::kFaultTemperature) return;  // no motion
  if (sta_ == g::kStaActivating) {
    gflt_ = g::kFaultActionDelayed;
    motion_pending_ = true;
    return;
  }
  if (sta_ != g::kStaActivated) {
    gflt_ = g::kFaultNotActivated;
    return;
  }
  if (!prev.go_to || prev.position != next.position) {
    start_motion();  // a new request; the same one again changes nothing but the speed
  } else {
    speed_mps_ = g::byte_to_speed(config_.hande, next.speed);
  }
}

void SimulatedHande::start_motion() {
  target_m_ = g::byte_to_opening(config_.hande, command_.position);
  speed_mps_ = g::byte_to_speed(config_.hande, command_.speed);
  moving_ = true;
  obj_ = 0;
}

double SimulatedHande::closing_contact(std::int64_t now_ns) const {
  return contact_ != nullptr ? contact_->closing_contact_m(now_ns) : object_width_m_;
}

double SimulatedHande::opening_contact(std::int64_t now_ns) const {
  return contact_ != nullptr ? contact_->opening_contact_m(now_ns) : obstacle_m_;
}

void SimulatedHande::step(std::int64_t now_ns) {
  if (!started_) {
    started_ = true;
    now_ns_ = now_ns;
  }
  if (now_ns <= now_ns_) return;
  std::int64_t t = now_ns_;
  if (sta_ == g::kStaActivating && activation_done_ns_ <= now_ns) {
    t = std::max(t, activation_done_ns_);
    sta_ = g::kStaActivated;
    opening_m_ = config_.hande.stroke_m;
    target_m_ = opening_m_;
    if (gflt_ == g::kFaultActionDelayed) gflt_ = 0;
    if (motion_pending_) {
      motion_pending_ = false;
      start_motion();
    }
  }
  // A held object that is taken away (or shrinks): the fingers close on, as the gripper does.
  if (obj_ == 2 && !moving_ && command_.go_to && closing_contact(now_ns) < opening_m_ - kEpsM) {
    moving_ = true;
    obj_ = 0;
  }
  if (moving_ && !g::is_major_fault(gflt_)) {
    const double travel = speed_mps_ * static_cast<double>(now_ns - t) * 1e-9;
    if (target_m_ < opening_m_ - kEpsM) {  // closing
      const double c = closing_contact(now_ns);
      const bool contact = c > target_m_ && c <= opening_m_ + kEpsM;
      const double next = opening_m_ - travel;
      if (contact && next <= c) {
        opening_m_ = std::min(opening_m_, c);
        moving_ = false;
        obj_ = 2;
      } else if (next <= target_m_) {
        opening_m_ = target_m_;
        moving_ = false;
        obj_ = 3;
      } else {
        opening_m_ = next;
      }
    } else if (target_m_ > opening_m_ + kEpsM) {  // opening
      const double o = opening_contact(now_ns);
      const bool contact = o > 0.0 && o < target_m_ && o >= opening_m_ - kEpsM;
      const double next = opening_m_ + travel;
      if (contact && next >= o) {
        opening_m_ = std::max(opening_m_, o);
        moving_ = false;
        obj_ = 1;
      } else if (next >= target_m_) {
        opening_m_ = target_m_;
        moving_ = false;
        obj_ = 3;
      } else {
        opening_m_ = next;
      }
    } else {
      opening_m_ = target_m_;
      moving_ = false;
      obj_ = 3;
    }
  }
  now_ns_ = now_ns;
}

void SimulatedHande::inject_fault(std::uint8_t gflt) {
  gflt_ = static_cast<std::uint8_t>(gflt & 0x0F);
  if (g::is_major_fault(gflt_)) moving_ = false;
}

g::HandeStatus SimulatedHande::status() const {
  g::HandeStatus s;
  s.activated_echo = command_.activate;
  s.go_to_echo = command_.go_to;
  s.sta = sta_;
  s.obj = command_.go_to ? obj_ : 0;
  s.gflt = gflt_;
  s.kflt = kflt_;
  s.position_echo = command_.position;
  s.position = g::opening_to_byte(config_.hande, opening_m_);
  // Plausible currents (about 10 mA per unit): moving draws a little, holding grows with force.
  if (moving_) {
    s.current = 25;
  } else if (obj_ == 1 || obj_ == 2) {
    s.current = static_cast<std::uint8_t>(10 + command_.force / 4);
  }
  return s;
}

}  // namespace labmm::drivers::sim
