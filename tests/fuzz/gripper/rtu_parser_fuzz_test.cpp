// Mutation fuzzing of the Modbus RTU parsers: valid frames (requests and responses of functions
// 3 and 16, exceptions, other functions) are mutated (bit flips, byte overwrites, insertions,
// deletions, truncations, random tails) and fed to every parser and to the simulated slave. The
// properties: nothing reads out of bounds (ASan/UBSan trees), a frame the parser accepts has a
// valid CRC and re-encodes to the same bytes, a length never exceeds the input, every answer of
// the slave is itself a valid response, and an unmutated frame always parses back to its fields.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "labmm/drivers/gripper/hande_driver.hpp"
#include "labmm/drivers/gripper/hande_registers.hpp"
#include "labmm/drivers/gripper/rtu_codec.hpp"
#include "labmm/drivers/sim/hande/hande_rtu_slave.hpp"
#include "labmm/drivers/sim/hande/rtu_frame_assembler.hpp"
#include "labmm/drivers/sim/hande/simulated_hande.hpp"
#include "labmm/test/test_options.hpp"

namespace g = labmm::drivers::gripper;
namespace sim = labmm::drivers::sim;

namespace {

// SplitMix64: explicit, seeded, the same on every standard library.
struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  std::uint32_t below(std::uint32_t n) { return static_cast<std::uint32_t>(next() % n); }
  std::uint8_t byte() { return static_cast<std::uint8_t>(next()); }
};

using Frame = std::vector<std::uint8_t>;

void append_crc(Frame& f) {
  const std::uint16_t crc = g::crc16_modbus(f);
  f.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  f.push_back(static_cast<std::uint8_t>(crc >> 8));
}

// A plausible address: mostly the Hand-E's blocks, sometimes anywhere.
std::uint16_t address(Rng& r) {
  switch (r.below(4)) {
    case 0:
      return static_cast<std::uint16_t>(0x03E8 + r.below(4));
    case 1:
      return static_cast<std::uint16_t>(0x07D0 + r.below(4));
    default:
      return static_cast<std::uint16_t>(r.next());
  }
}

struct Seed {
  Frame bytes;
  bool request = true;
  std::uint8_t function = 0;
};

Seed make_seed(Rng& r) {
  std::array<std::uint8_t, g::kRtuMaxFrame> out{};
  std::array<std::uint16_t, 20> values{};
  for (auto& v : values) v = static_cast<std::uint16_t>(r.next());
  const std::uint8_t slave = r.below(4) == 0 ? r.byte() : 9;
  Seed s;
  std::size_t n = 0;
  switch (r.below(6)) {
    case 0:
      s.function = g::kFunctionReadHolding;
      n = g::encode_read_request(slave, address(r), static_cast<std::uint16_t>(1 + r.below(20)),
                                 out);
      break;
    case 1:
      s.function = g::kFunctionWriteMultiple;
      n = g::encode_write_request(slave, address(r), std::span(values).first(1 + r.below(20)), out);
      break;
    case 2:
      s.request = false;
      s.function = g::kFunctionReadHolding;
      n = g::encode_read_response(slave, std::span(values).first(1 + r.below(20)), out);
      break;
    case 3:
      s.request = false;
      s.function = g::kFunctionWriteMultiple;
      n = g::encode_write_response(slave, address(r), static_cast<std::uint16_t>(r.next()), out);
      break;
    case 4:
      s.request = false;
      s.function = r.below(2) == 0 ? g::kFunctionReadHolding : g::kFunctionWriteMultiple;
      n = g::encode_exception(slave, s.function, static_cast<g::ModbusException>(1 + r.below(4)),
                              out);
      break;
    default: {  // another function, any body
      auto fn = static_cast<std::uint8_t>(r.below(2) == 0 ? r.byte() : 4 + r.below(3));
      if (fn == g::kFunctionReadHolding || fn == g::kFunctionWriteMultiple) fn = 4;
      Frame f{slave, fn};
      const std::uint32_t body = r.below(12);
      for (std::uint32_t i = 0; i < body; ++i) f.push_back(r.byte());
      append_crc(f);
      s.bytes = f;
      s.function = f[1];
      return s;
    }
  }
  s.bytes.assign(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n));
  return s;
}

void mutate(Rng& r, Frame& f) {
  const std::uint32_t edits = 1 + r.below(4);
  for (std::uint32_t e = 0; e < edits; ++e) {
    switch (r.below(7)) {
      case 0:
        if (!f.empty()) f[r.below(static_cast<std::uint32_t>(f.size()))] ^= 1U << r.below(8);
        break;
      case 1:
        if (!f.empty()) f[r.below(static_cast<std::uint32_t>(f.size()))] = r.byte();
        break;
      case 2:
        if (f.size() < 300) {
          f.insert(f.begin() + r.below(static_cast<std::uint32_t>(f.size() + 1)), r.byte());
        }
        break;
      case 3:
        if (!f.empty()) f.erase(f.begin() + r.below(static_cast<std::uint32_t>(f.size())));
        break;
      case 4:
        f.resize(r.below(static_cast<std::uint32_t>(f.size() + 1)));
        break;
      case 5: {
        const std::uint32_t tail = r.below(20);
        for (std::uint32_t i = 0; i < tail && f.size() < 300; ++i) f.push_back(r.byte());
        break;
      }
      default:
        // Re-seal: a mutation that survives the CRC reaches the field checks.
        if (f.size() >= 2) {
          f.resize(f.size() - 2);
          append_crc(f);
        }
        break;
    }
  }
}

// Checks an accepted frame: its CRC holds and re-encoding gives the same bytes.
void check_request(const Frame& in, const g::RtuFrame& f, std::size_t len) {
  ASSERT_LE(len, in.size());
  ASSERT_GE(len, 4U);
  EXPECT_EQ(g::crc16_modbus(std::span(in.data(), len)), 0);  // CRC over frame + CRC is 0
  std::array<std::uint8_t, g::kRtuMaxFrame> out{};
  std::size_t n = 0;
  if (f.function == g::kFunctionReadHolding && f.count >= 1 && f.count <= g::kMaxReadCount) {
    n = g::encode_read_request(f.slave, f.address, f.count, out);
  } else if (f.function == g::kFunctionWriteMultiple && f.count >= 1 &&
             f.count <= f.values.size()) {
    n = g::encode_write_request(f.slave, f.address, std::span(f.values).first(f.count), out);
  } else {
    return;
  }
  ASSERT_EQ(n, len);
  EXPECT_TRUE(std::equal(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n), in.begin()));
}

}  // namespace

TEST(RtuParserFuzz, MutatedFramesNeverBreakTheParsers) {
  const std::uint64_t cases = labmm::test::case_count(20000);
  Rng rng{labmm::test::seed()};
  sim::SimulatedHandeConfig sc;
  sc.activation_duration_ns = 1'000'000;
  sim::SimulatedHande hande(sc);
  sim::HandeRtuSlave slave(hande, 9);
  sim::RtuFrameAssembler assembler(1000);
  std::array<std::uint8_t, g::kRtuMaxFrame> response{};
  std::array<std::uint8_t, g::kRtuMaxFrame> cut{};
  std::uint64_t accepted_mutants = 0;
  std::uint64_t answers = 0;
  std::int64_t t = 0;

  for (std::uint64_t i = 0; i < cases; ++i) {
    Seed seed = make_seed(rng);
    g::RtuFrame f;
    std::size_t len = 0;
    // The seed itself always parses back.
    if (seed.request) {
      ASSERT_EQ(g::parse_rtu_request(seed.bytes, f, len), g::RtuParse::kOk) << "case " << i;
      ASSERT_EQ(len, seed.bytes.size());
    } else {
      ASSERT_EQ(g::parse_rtu_response(seed.bytes, seed.function, f, len), g::RtuParse::kOk)
          << "case " << i;
      ASSERT_EQ(len, seed.bytes.size());
    }

    Frame m = seed.bytes;
    mutate(rng, m);
    if (g::parse_rtu_request(m, f, len) == g::RtuParse::kOk) {
      ++accepted_mutants;
      check_request(m, f, len);
    }
    const std::size_t want = g::rtu_request_length(m);
    if (want != 0) {
      EXPECT_GE(want, 8U);
    }
    for (const std::uint8_t fn : {g::kFunctionReadHolding, g::kFunctionWriteMultiple}) {
      if (g::parse_rtu_response(m, fn, f, len) == g::RtuParse::kOk) {
        ASSERT_LE(len, m.size());
        EXPECT_EQ(g::crc16_modbus(std::span(m.data(), len)), 0);
      }
    }
    // The slave answers only with valid responses to the function asked.
    t += 100'000;
    const std::size_t r = slave.handle(m, t, response);
    if (r > 0) {
      ++answers;
      ASSERT_GE(m.size(), 2U);
      g::RtuFrame a;
      std::size_t alen = 0;
      ASSERT_EQ(g::parse_rtu_response(std::span(response.data(), r), m[1], a, alen),
                g::RtuParse::kOk);
      EXPECT_EQ(alen, r);
      EXPECT_EQ(a.slave, 9);
    }
    // And the stream framing copes with any bytes.
    assembler.push(m, t);
    for (std::size_t c = assembler.pop(t + 2000, cut); c > 0; c = assembler.pop(t + 2000, cut)) {
      ASSERT_LE(c, g::kRtuMaxFrame);
    }
  }
  // The harness reaches the interesting paths (not only CRC rejections).
  if (cases >= 10000) {
    EXPECT_GT(accepted_mutants, cases / 100);
    EXPECT_GT(answers, cases / 100);
  }
  std::printf("fuzz: %llu cases, %llu mutants accepted, %llu answered\n",
              static_cast<unsigned long long>(cases),
              static_cast<unsigned long long>(accepted_mutants),
              static_cast<unsigned long long>(answers));
}

namespace {

namespace rt = labmm::core::runtime;

// A port that answers at random: random status registers, random failures, random latency.
class RandomPort final : public rt::RegisterPort {
 public:
  explicit RandomPort(Rng& rng) : rng_(rng) {}
  bool try_start(const rt::RegisterRequest& r, std::int64_t) override {
    if (pending_) return false;
    pending_ = true;
    last_ = r;
    ++started;
    return true;
  }
  bool try_complete(rt::RegisterReply& reply, std::int64_t) override {
    if (!pending_ || rng_.below(3) == 0) return false;  // sometimes a step or two late
    pending_ = false;
    reply = rt::RegisterReply{};
    const std::uint32_t roll = rng_.below(20);
    if (roll < 2) {
      reply.status = rt::RegisterStatus::kTimeout;
    } else if (roll < 3) {
      reply.status = rt::RegisterStatus::kCrcError;
    } else if (roll < 4) {
      reply.status = rt::RegisterStatus::kException;
      reply.exception_code = static_cast<std::uint8_t>(1 + rng_.below(4));
    } else if (roll < 5) {
      reply.status = rt::RegisterStatus::kIoError;
    } else if (last_.op == rt::RegisterOp::kReadHolding) {
      reply.count = last_.count;
      // Mostly a coherent gripper (activated, echoing the last write), sometimes noise.
      for (std::size_t i = 0; i < 3; ++i) reply.values[i] = static_cast<std::uint16_t>(rng_.next());
      if (rng_.below(2) == 0) {
        g::HandeStatus s =
            g::decode_status(std::span<const std::uint16_t, 3>(reply.values.data(), 3));
        s.sta = g::kStaActivated;
        s.gflt = rng_.below(4) == 0 ? s.gflt : 0;
        s.go_to_echo = true;
        s.position_echo = written_position_;
        reply.values = {};
        const auto regs = g::encode_status(s);
        for (std::size_t i = 0; i < 3; ++i) reply.values[i] = regs[i];
      }
    } else {
      written_position_ = static_cast<std::uint8_t>(last_.values[1] & 0xFF);
    }
    return true;
  }
  bool busy() const override { return pending_; }
  std::uint64_t started = 0;

 private:
  Rng& rng_;
  bool pending_ = false;
  rt::RegisterRequest last_{};
  std::uint8_t written_position_ = 0;
};

}  // namespace

TEST(HandeDriverFuzz, RandomAnswersNeverWedgeTheStateMachine) {
  const std::uint64_t scenarios = std::max<std::uint64_t>(1, labmm::test::case_count(20000) / 1000);
  Rng rng{labmm::test::seed() ^ 0xD1CEULL};
  std::uint64_t finished = 0;
  for (std::uint64_t sc = 0; sc < scenarios; ++sc) {
    RandomPort port(rng);
    g::HandeConfig cfg;
    cfg.poll_period_ns = 5'000'000;
    cfg.activation_timeout_ns = 300'000'000;
    cfg.motion_timeout_margin_ns = 100'000'000;
    cfg.exchange_timeout_ns = 50'000'000;
    g::HandeDriver driver(port, cfg);
    std::int64_t t = 0;
    std::int64_t command_at = 0;
    std::uint32_t seq = 0;
    for (int i = 0; i < 3000; ++i) {
      if (rng.below(200) == 0) {
        if (rng.below(3) == 0) {
          driver.activate();
        } else {
          // Sometimes out of range: must be refused without side effects.
          const double opening = static_cast<double>(rng.below(60)) * 0.001;
          const std::uint32_t before = driver.status().command_seq;
          const bool accepted = driver.move(opening, 0.1, 60.0);
          EXPECT_EQ(accepted, opening <= cfg.stroke_m + 1e-12);
          if (!accepted) {
            EXPECT_EQ(driver.status().command_seq, before);
          }
        }
        command_at = t;
      }
      t += 1'000'000;
      driver.step(t);
      const auto& s = driver.status();
      ASSERT_GE(s.command_seq, seq);
      seq = s.command_seq;
      ASSERT_GE(s.opening_m, 0.0);
      ASSERT_LE(s.opening_m, cfg.stroke_m + 1e-12);
      ASSERT_LE(static_cast<int>(s.state), static_cast<int>(rt::GripperState::kNoAnswer));
      // Every command ends: activation and motion timeouts bound it (plus the exchanges).
      if (s.command_result == rt::GripperCommandResult::kPending) {
        ASSERT_LT(t - command_at, 2'000'000'000) << "scenario " << sc << " step " << i;
      }
    }
    if (driver.status().command_result != rt::GripperCommandResult::kPending) ++finished;
    // Every started exchange was accounted for once (one may still be in flight at the end).
    const auto& s = driver.status();
    const std::uint64_t accounted =
        std::uint64_t{s.exchanges_ok} + s.timeouts + s.crc_errors + s.io_errors + s.exceptions;
    EXPECT_LE(accounted, port.started);
    EXPECT_GE(accounted + 1, port.started);
  }
  EXPECT_GT(finished, 0U);
}
