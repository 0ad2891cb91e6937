#pragma once
// The Hand-E's register behaviour, stepped with time as an argument (deterministic): activation
// on a rising edge of rACT, finger motion at the requested speed, stopping on contact (gOBJ = 2
// closing, 1 opening) or at the target (gOBJ = 3), and faults on request with the gripper's
// recovery rules (major faults need a rising edge of rACT).
//
// The finger physics is a seam: by default an object of a set width sits between the fingers;
// the Bullet simulation supplies a FingerContact instead.
#include <cstdint>
#include <span>

#include "labmm/drivers/gripper/hande_config.hpp"
#include "labmm/drivers/gripper/hande_registers.hpp"
#include "labmm/drivers/gripper/rtu_codec.hpp"

namespace labmm::drivers::sim {

// Where the fingers meet something, as openings (distance between the fingers). A value <= 0
// means nothing there.
class FingerContact {
 public:
  virtual ~FingerContact() = default;
  // Closing fingers stop at this opening (an object's width).
  virtual double closing_contact_m(std::int64_t now_ns) const = 0;
  // Opening fingers stop at this opening (e.g. inside a ring or a tube).
  virtual double opening_contact_m(std::int64_t now_ns) const = 0;
};

struct SimulatedHandeConfig {
  gripper::HandeConfig hande{};                         // stroke, speed and force ranges
  std::int64_t activation_duration_ns = 1'500'000'000;  // the real one takes a few seconds
  double initial_opening_m = 0.025;
};

class SimulatedHande {
 public:
  explicit SimulatedHande(const SimulatedHandeConfig& config);

  // Register access as the Modbus slave performs it, at time now_ns. They return 0 or the
  // Modbus exception code to answer with.
  std::uint8_t read_registers(std::uint16_t address, std::uint16_t count,
                              std::span<std::uint16_t> out, std::int64_t now_ns);
  std::uint8_t write_registers(std::uint16_t address, std::span<const std::uint16_t> values,
                               std::int64_t now_ns);

  // Advances the fingers to now_ns (never backwards).
  void step(std::int64_t now_ns);

  // Test and simulation inputs.
  void set_object_width_m(double width_m) { object_width_m_ = width_m; }
  void set_opening_obstacle_m(double opening_m) { obstacle_m_ = opening_m; }
  void set_contact(const FingerContact* contact) { contact_ = contact; }
  void inject_fault(std::uint8_t gflt);
  void clear_fault() { gflt_ = 0; }  // e.g. the gripper has cooled down (0x08)
  void set_controller_fault(std::uint8_t kflt) { kflt_ = kflt; }

  double opening_m() const { return opening_m_; }
  gripper::HandeStatus status() const;
  const gripper::HandeCommand& command() const { return command_; }

 private:
  void apply_command(const gripper::HandeCommand& next, std::int64_t now_ns);
  void start_motion();
  double closing_contact(std::int64_t now_ns) const;
  double opening_contact(std::int64_t now_ns) const;

  SimulatedHandeConfig config_;
  std::int64_t now_ns_ = 0;
  bool started_ = false;
  gripper::RegisterBlock command_regs_{};
  gripper::HandeCommand command_{};

  std::uint8_t sta_ = gripper::kStaReset;
  std::int64_t activation_done_ns_ = 0;
  std::uint8_t obj_ = 0;
  bool moving_ = false;
  double opening_m_;
  double target_m_;
  double speed_mps_ = 0.0;
  std::uint8_t gflt_ = 0;
  std::uint8_t kflt_ = 0;
  bool motion_pending_ = false;  // a go-to that waits for the activation to finish (0x05)

  double object_width_m_ = 0.0;
  double obstacle_m_ = 0.0;
  const FingerContact* contact_ = nullptr;
};

}  // namespace labmm::drivers::sim
