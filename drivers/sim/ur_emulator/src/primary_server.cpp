#include "labmm/drivers/sim/ur_emulator/primary_server.hpp"

namespace labmm::drivers::sim {

using core::runtime::IoStatus;
using core::runtime::OpenStatus;

PrimaryServer::PrimaryServer(core::runtime::ConnectableStream& stream, ScriptSink& sink,
                             const PrimaryIdentity& id)
    : stream_(stream), assembler_(sink), id_(id) {}

void PrimaryServer::send(std::size_t n) {
  if (n > 0) {
    tx_.append(std::span<const std::byte>(scratch_).first(n));
  }
}

void PrimaryServer::send_key(std::uint64_t ts, std::string_view title, std::string_view text) {
  if (connected_) {
    send(ur::primary::write_key(scratch_, ts, {0, 0, title, text}));
  }
}

void PrimaryServer::send_runtime_exception(std::uint64_t ts, std::string_view text,
                                           std::uint32_t line, std::uint32_t column) {
  if (connected_) {
    send(ur::primary::write_runtime_exception(scratch_, ts, {line, column, text}));
  }
}

void PrimaryServer::close() {
  stream_.close();
  connected_ = false;
}

void PrimaryServer::step(std::uint64_t cycle, std::uint64_t state_every,
                         const ur::primary::RobotModeData& mode, bool may_accept) {
  if ((!connected_ && !may_accept) || stream_.open_step() != OpenStatus::kConnected) {
    connected_ = false;
    return;
  }
  if (!connected_) {
    connected_ = true;
    idle_ = 0;
    tx_.clear();
    assembler_.reset();
    send(ur::primary::write_version(scratch_, mode.timestamp, id_.version));
    send(ur::primary::write_robot_state(scratch_, mode, &id_.config, &id_.kinematics));
  }
  bool active = false;
  for (std::size_t got = 0; got < kReadBytesPerCycle;) {
    const auto r = stream_.read_some(rx_);
    if (r.status == IoStatus::kOk) {
      assembler_.feed(std::string_view(reinterpret_cast<const char*>(rx_.data()), r.bytes));
      got += r.bytes;
      active = true;
      continue;
    }
    if (r.status == IoStatus::kWouldBlock) {
      break;
    }
    close();
    return;
  }
  if (state_every > 0 && cycle % state_every == 0) {
    send(ur::primary::write_robot_state(scratch_, mode, &id_.config, &id_.kinematics));
  }
  const std::size_t before = tx_.pending();
  if (tx_.flush(stream_) != IoStatus::kOk) {
    close();
    return;
  }
  active = active || tx_.pending() < before;
  idle_ = active ? 0 : idle_ + 1;
}

}  // namespace labmm::drivers::sim
