// RTDE codec: every package type both ways, framing, the field dictionary and recipes.
#include <gtest/gtest.h>

#include <array>
#include <cstring>

#include "labmm/drivers/ur/rtde_codec.hpp"
#include "labmm/drivers/ur/rtde_fields.hpp"
#include "labmm/drivers/ur/rtde_recipe.hpp"
#include "labmm/drivers/ur/wire.hpp"

namespace {
namespace rtde = labmm::drivers::ur::rtde;
using labmm::drivers::ur::RtdeRecipe;
using labmm::drivers::ur::RtdeType;

std::array<std::byte, 4096> buf;

rtde::FrameView frame_of(std::size_t n) {
  rtde::FrameView f;
  std::size_t used = 0;
  EXPECT_EQ(rtde::next_frame(std::span<const std::byte>(buf).first(n), f, used),
            rtde::FrameResult::kFrame);
  EXPECT_EQ(used, n);
  return f;
}

std::string_view text(std::span<const std::byte> s) {
  return {reinterpret_cast<const char*>(s.data()), s.size()};
}

TEST(RtdeCodec, RequestProtocolVersionHasTheDocumentedBytes) {
  const auto n = rtde::write_request_protocol_version(buf, 2);
  ASSERT_EQ(n, 5U);
  EXPECT_EQ(buf[0], std::byte{0});
  EXPECT_EQ(buf[1], std::byte{5});
  EXPECT_EQ(buf[2], std::byte{'V'});
  EXPECT_EQ(buf[3], std::byte{0});
  EXPECT_EQ(buf[4], std::byte{2});
  const auto f = frame_of(n);
  EXPECT_EQ(rtde::parse_protocol_version_request(f.payload), 2);
}

TEST(RtdeCodec, AcceptedRepliesForVersionStartPause) {
  for (auto type : {rtde::kRequestProtocolVersion, rtde::kStart, rtde::kPause}) {
    for (bool ok : {true, false}) {
      const auto f = frame_of(rtde::write_accepted(buf, type, ok));
      EXPECT_EQ(f.type, type);
      EXPECT_EQ(rtde::parse_accepted(f.payload), ok);
    }
  }
  EXPECT_EQ(frame_of(rtde::write_start(buf)).type, rtde::kStart);
  EXPECT_EQ(frame_of(rtde::write_pause(buf)).payload.size(), 0U);
}

TEST(RtdeCodec, ControllerVersionIsFourUint32) {
  EXPECT_EQ(rtde::write_get_urcontrol_version(buf), 3U);
  const auto n = rtde::write_urcontrol_version(buf, {5, 15, 2, 1234});
  ASSERT_EQ(n, 19U);
  const auto v = rtde::parse_urcontrol_version(frame_of(n).payload);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->major, 5U);
  EXPECT_EQ(v->minor, 15U);
  EXPECT_EQ(v->bugfix, 2U);
  EXPECT_EQ(v->build, 1234U);
  EXPECT_FALSE(rtde::parse_urcontrol_version(frame_of(n).payload.first(15)));
}

TEST(RtdeCodec, SetupOutputsV2CarriesFrequencyV1DoesNot) {
  auto f = frame_of(rtde::write_setup_outputs(buf, 2, 125.0, "timestamp,actual_q"));
  auto r = rtde::parse_setup_outputs_request(f.payload, 2);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->frequency_hz, 125.0);
  EXPECT_EQ(r->names, "timestamp,actual_q");
  f = frame_of(rtde::write_setup_outputs(buf, 1, 125.0, "timestamp"));
  EXPECT_EQ(f.payload.size(), 9U);
  r = rtde::parse_setup_outputs_request(f.payload, 1);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->names, "timestamp");
}

TEST(RtdeCodec, SetupRepliesWithAndWithoutRecipeId) {
  auto f = frame_of(rtde::write_setup_reply(buf, rtde::kSetupOutputs, true, 3, "DOUBLE,VECTOR6D"));
  auto r = rtde::parse_setup_reply(f.payload, true);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->recipe_id, 3);
  EXPECT_EQ(r->types, "DOUBLE,VECTOR6D");
  f = frame_of(rtde::write_setup_reply(buf, rtde::kSetupOutputs, false, 0, "DOUBLE"));
  r = rtde::parse_setup_reply(f.payload, false);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->types, "DOUBLE");
  f = frame_of(rtde::write_setup_inputs(buf, "input_int_register_24"));
  EXPECT_EQ(f.type, rtde::kSetupInputs);
  EXPECT_EQ(text(f.payload), "input_int_register_24");
}

TEST(RtdeCodec, DataPackageValuesDecodeByRecipeOffsets) {
  RtdeRecipe r;
  ASSERT_TRUE(r.add_csv(
      "timestamp,actual_q,robot_mode,actual_digital_input_bits,elbow_position,tool_output_mode"));
  EXPECT_EQ(r.payload_bytes(), 8U + 48U + 4U + 8U + 24U + 1U);
  std::array<std::byte, 256> values{};
  labmm::drivers::ur::BeWriter w(values);
  w.f64(123.5);
  for (int i = 0; i < 6; ++i) {
    w.f64(0.1 * i);
  }
  w.i32(-1);
  w.u64(0x0102030405060708ULL);
  for (int i = 0; i < 3; ++i) {
    w.f64(i + 1.0);
  }
  w.u8(7);
  ASSERT_EQ(w.size(), r.payload_bytes());
  for (bool with_id : {true, false}) {
    const auto f = frame_of(rtde::write_data_package(buf, with_id, 1, w.written()));
    const auto p = rtde::parse_data_package(f.payload, with_id);
    ASSERT_TRUE(p);
    EXPECT_EQ(p->values.size(), r.payload_bytes());
    EXPECT_EQ(rtde::read_double(p->values, r.offset(0)), 123.5);
    EXPECT_EQ(rtde::read_vector6d(p->values, r.offset(1))[5], 0.5);
    EXPECT_EQ(rtde::read_int32(p->values, r.offset(2)), -1);
    EXPECT_EQ(rtde::read_uint64(p->values, r.offset(3)), 0x0102030405060708ULL);
    EXPECT_EQ(rtde::read_vector3d(p->values, r.offset(4))[2], 3.0);
    EXPECT_EQ(rtde::read_uint8(p->values, r.offset(5)), 7);
  }
}

TEST(RtdeCodec, TextMessageV1AndV2) {
  auto f = frame_of(rtde::write_text_message(buf, 2, "hello", "RTDE", 3));
  auto m = rtde::parse_text_message(f.payload, 2);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->message, "hello");
  EXPECT_EQ(m->source, "RTDE");
  EXPECT_EQ(m->level, 3);
  f = frame_of(rtde::write_text_message(buf, 1, "old", "", 2));
  m = rtde::parse_text_message(f.payload, 1);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->message, "old");
  EXPECT_EQ(m->level, 2);
}

TEST(RtdeCodec, FramingNeedsMoreAndRejectsBadSizes) {
  const auto n = rtde::write_urcontrol_version(buf, {5, 1, 1, 1});
  rtde::FrameView f;
  std::size_t used = 0;
  for (std::size_t cut = 0; cut < n; ++cut) {
    EXPECT_EQ(rtde::next_frame(std::span<const std::byte>(buf).first(cut), f, used),
              rtde::FrameResult::kNeedMore);
  }
  buf[0] = std::byte{0};
  buf[1] = std::byte{2};  // size 2 < header
  EXPECT_EQ(rtde::next_frame(std::span<const std::byte>(buf).first(8), f, used),
            rtde::FrameResult::kInvalid);
  buf[0] = std::byte{0xFF};
  EXPECT_EQ(rtde::next_frame(std::span<const std::byte>(buf).first(8), f, used),
            rtde::FrameResult::kInvalid);
}

TEST(RtdeFields, OfficialTypesAndRegisterBanks) {
  using labmm::drivers::ur::rtde_find_field;
  EXPECT_EQ(rtde_find_field("actual_q")->type, RtdeType::kVector6d);
  EXPECT_EQ(rtde_find_field("robot_mode")->type, RtdeType::kInt32);
  EXPECT_EQ(rtde_find_field("runtime_state")->type, RtdeType::kUint32);
  EXPECT_EQ(rtde_find_field("joint_mode")->type, RtdeType::kVector6Int32);
  EXPECT_EQ(rtde_find_field("actual_digital_input_bits")->type, RtdeType::kUint64);
  EXPECT_EQ(rtde_find_field("tool_output_mode")->type, RtdeType::kUint8);
  EXPECT_EQ(rtde_find_field("input_bit_register_64")->type, RtdeType::kBool);
  EXPECT_EQ(rtde_find_field("input_int_register_47")->index, 47);
  EXPECT_TRUE(rtde_find_field("input_int_register_24")->input);
  EXPECT_FALSE(rtde_find_field("output_int_register_24")->input);
  EXPECT_FALSE(rtde_find_field("input_int_register_48"));
  EXPECT_FALSE(rtde_find_field("input_bit_register_63"));
  EXPECT_FALSE(rtde_find_field("input_int_register_07"));
  EXPECT_FALSE(rtde_find_field("no_such_field"));
  EXPECT_EQ(labmm::drivers::ur::rtde_type_name(RtdeType::kVector6Uint32), "VECTOR6UINT32");
  EXPECT_EQ(labmm::drivers::ur::rtde_type_from_name("VECTOR3D"), RtdeType::kVector3d);
  EXPECT_EQ(labmm::drivers::ur::rtde_type_size(RtdeType::kVector6Int32), 24U);
}

TEST(RtdeRecipe, RejectsUnknownNamesAndKeepsTheCsv) {
  RtdeRecipe r;
  EXPECT_FALSE(r.add_csv("timestamp,bogus"));
  EXPECT_TRUE(r.empty());
  ASSERT_TRUE(r.add_csv("timestamp,actual_qd"));
  EXPECT_EQ(r.names_csv(), "timestamp,actual_qd");
  EXPECT_EQ(r.find("actual_qd"), 1U);
  EXPECT_EQ(r.offset(1), 8U);
  EXPECT_EQ(r.name(1), "actual_qd");
}

}  // namespace
