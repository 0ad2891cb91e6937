#include "labmm/drivers/ur/rtde_fields.hpp"

#include <array>

namespace labmm::drivers::ur {
namespace {

struct Entry {
  std::string_view name;  // full name, or the prefix of a bank
  RtdeType type;
  bool input;
  std::int16_t bank_lo;  // -1: not a bank
  std::int16_t bank_hi;
};

using T = RtdeType;
// UR's RTDE guide, the controller's dictionary (shared/specs/ur_protocol.md).
constexpr std::array kEntries{
    Entry{"speed_slider_mask", T::kUint32, true, -1, -1},
    Entry{"speed_slider_fraction", T::kDouble, true, -1, -1},
    Entry{"standard_digital_output_mask", T::kUint8, true, -1, -1},
    Entry{"standard_digital_output", T::kUint8, true, -1, -1},
    Entry{"configurable_digital_output_mask", T::kUint8, true, -1, -1},
    Entry{"configurable_digital_output", T::kUint8, true, -1, -1},
    Entry{"standard_analog_output_mask", T::kUint8, true, -1, -1},
    Entry{"standard_analog_output_type", T::kUint8, true, -1, -1},
    Entry{"standard_analog_output_0", T::kDouble, true, -1, -1},
    Entry{"standard_analog_output_1", T::kDouble, true, -1, -1},
    Entry{"external_force_torque", T::kVector6d, true, -1, -1},
    Entry{"input_bit_registers0_to_31", T::kUint32, true, -1, -1},
    Entry{"input_bit_registers32_to_63", T::kUint32, true, -1, -1},
    Entry{"input_bit_register_", T::kBool, true, 64, 127},
    Entry{"input_int_register_", T::kInt32, true, 0, 47},
    Entry{"input_double_register_", T::kDouble, true, 0, 47},
    Entry{"tool_digital_output_mask", T::kUint8, true, -1, -1},
    Entry{"tool_digital_output", T::kUint8, true, -1, -1},
    Entry{"timestamp", T::kDouble, false, -1, -1},
    Entry{"target_q", T::kVector6d, false, -1, -1},
    Entry{"target_qd", T::kVector6d, false, -1, -1},
    Entry{"target_qdd", T::kVector6d, false, -1, -1},
    Entry{"target_current", T::kVector6d, false, -1, -1},
    Entry{"target_moment", T::kVector6d, false, -1, -1},
    Entry{"actual_q", T::kVector6d, false, -1, -1},
    Entry{"actual_qd", T::kVector6d, false, -1, -1},
    Entry{"actual_current", T::kVector6d, false, -1, -1},
    Entry{"actual_current_window", T::kVector6d, false, -1, -1},
    Entry{"actual_current_as_torque", T::kVector6d, false, -1, -1},
    Entry{"joint_control_output", T::kVector6d, false, -1, -1},
    Entry{"actual_TCP_pose", T::kVector6d, false, -1, -1},
    Entry{"actual_TCP_speed", T::kVector6d, false, -1, -1},
    Entry{"actual_TCP_force", T::kVector6d, false, -1, -1},
    Entry{"target_TCP_pose", T::kVector6d, false, -1, -1},
    Entry{"target_TCP_speed", T::kVector6d, false, -1, -1},
    Entry{"tcp_offset", T::kVector6d, false, -1, -1},
    Entry{"actual_TCP_acceleration", T::kVector6d, false, -1, -1},
    Entry{"target_TCP_acceleration", T::kVector6d, false, -1, -1},
    Entry{"actual_digital_input_bits", T::kUint64, false, -1, -1},
    Entry{"actual_configurable_digital_input_bits", T::kUint64, false, -1, -1},
    Entry{"joint_temperatures", T::kVector6d, false, -1, -1},
    Entry{"actual_execution_time", T::kDouble, false, -1, -1},
    Entry{"target_execution_time", T::kDouble, false, -1, -1},
    Entry{"robot_mode", T::kInt32, false, -1, -1},
    Entry{"joint_mode", T::kVector6Int32, false, -1, -1},
    Entry{"safety_mode", T::kInt32, false, -1, -1},
    Entry{"safety_status", T::kInt32, false, -1, -1},
    Entry{"actual_tool_accelerometer", T::kVector3d, false, -1, -1},
    Entry{"speed_scaling", T::kDouble, false, -1, -1},
    Entry{"target_speed_fraction", T::kDouble, false, -1, -1},
    Entry{"actual_momentum", T::kDouble, false, -1, -1},
    Entry{"actual_main_voltage", T::kDouble, false, -1, -1},
    Entry{"actual_robot_voltage", T::kDouble, false, -1, -1},
    Entry{"actual_robot_current", T::kDouble, false, -1, -1},
    Entry{"actual_joint_voltage", T::kVector6d, false, -1, -1},
    Entry{"actual_digital_output_bits", T::kUint64, false, -1, -1},
    Entry{"actual_configurable_digital_output_bits", T::kUint64, false, -1, -1},
    Entry{"runtime_state", T::kUint32, false, -1, -1},
    Entry{"elbow_position", T::kVector3d, false, -1, -1},
    Entry{"elbow_velocity", T::kVector3d, false, -1, -1},
    Entry{"robot_status_bits", T::kUint32, false, -1, -1},
    Entry{"safety_status_bits", T::kUint32, false, -1, -1},
    Entry{"analog_io_types", T::kUint32, false, -1, -1},
    Entry{"standard_analog_input0", T::kDouble, false, -1, -1},
    Entry{"standard_analog_input1", T::kDouble, false, -1, -1},
    Entry{"standard_analog_output0", T::kDouble, false, -1, -1},
    Entry{"standard_analog_output1", T::kDouble, false, -1, -1},
    Entry{"io_current", T::kDouble, false, -1, -1},
    Entry{"output_bit_registers0_to_31", T::kUint32, false, -1, -1},
    Entry{"output_bit_registers32_to_63", T::kUint32, false, -1, -1},
    Entry{"output_bit_register_", T::kBool, false, 64, 127},
    Entry{"output_int_register_", T::kInt32, false, 0, 47},
    Entry{"output_double_register_", T::kDouble, false, 0, 47},
    Entry{"actual_robot_energy_consumed", T::kDouble, false, -1, -1},
    Entry{"actual_robot_braking_energy_dissipated", T::kDouble, false, -1, -1},
    Entry{"encoder0_raw", T::kInt32, false, -1, -1},
    Entry{"encoder1_raw", T::kInt32, false, -1, -1},
    Entry{"euromap67_input_bits", T::kUint32, false, -1, -1},
    Entry{"euromap67_output_bits", T::kUint32, false, -1, -1},
    Entry{"euromap67_24V_voltage", T::kDouble, false, -1, -1},
    Entry{"euromap67_24V_current", T::kDouble, false, -1, -1},
    Entry{"tool_mode", T::kUint32, false, -1, -1},
    Entry{"tool_analog_input_types", T::kUint32, false, -1, -1},
    Entry{"tool_analog_input0", T::kDouble, false, -1, -1},
    Entry{"tool_analog_input1", T::kDouble, false, -1, -1},
    Entry{"tool_output_voltage", T::kInt32, false, -1, -1},
    Entry{"tool_output_current", T::kDouble, false, -1, -1},
    Entry{"tool_temperature", T::kDouble, false, -1, -1},
    Entry{"tool_output_mode", T::kUint8, false, -1, -1},
    Entry{"tool_digital_output0_mode", T::kUint8, false, -1, -1},
    Entry{"tool_digital_output1_mode", T::kUint8, false, -1, -1},
    Entry{"tcp_force_scalar", T::kDouble, false, -1, -1},
    Entry{"joint_position_deviation_ratio", T::kDouble, false, -1, -1},
    Entry{"collision_detection_ratio", T::kDouble, false, -1, -1},
    Entry{"ft_raw_wrench", T::kVector6d, false, -1, -1},
    Entry{"wrench_calc_from_currents", T::kVector6d, false, -1, -1},
    Entry{"payload", T::kDouble, false, -1, -1},
    Entry{"payload_cog", T::kVector3d, false, -1, -1},
    Entry{"payload_inertia", T::kVector6d, false, -1, -1},
    Entry{"script_control_line", T::kUint32, false, -1, -1},
    Entry{"time_scale_source", T::kInt32, false, -1, -1},
    Entry{"target_gravity", T::kVector3d, false, -1, -1},
    Entry{"target_base_acceleration", T::kVector6d, false, -1, -1},
    Entry{"control_step", T::kUint64, false, -1, -1},
    Entry{"target_base_wrench", T::kVector6d, false, -1, -1},
};

constexpr std::array<std::string_view, 10> kTypeNames{
    "BOOL",   "UINT8",    "UINT32",   "UINT64",       "INT32",
    "DOUBLE", "VECTOR3D", "VECTOR6D", "VECTOR6INT32", "VECTOR6UINT32"};

std::optional<int> parse_index(std::string_view digits) {
  if (digits.empty() || digits.size() > 3) {
    return std::nullopt;
  }
  int v = 0;
  for (char c : digits) {
    if (c < '0' || c > '9') {
      return std::nullopt;
    }
    v = v * 10 + (c - '0');
  }
  if (digits.size() > 1 && digits[0] == '0') {
    return std::nullopt;  // "input_int_register_07" is not a controller name
  }
  return v;
}

}  // namespace

std::size_t rtde_type_size(RtdeType type) {
  switch (type) {
    case T::kBool:
    case T::kUint8:
      return 1;
    case T::kUint32:
    case T::kInt32:
      return 4;
    case T::kUint64:
    case T::kDouble:
      return 8;
    case T::kVector3d:
      return 24;
    case T::kVector6d:
      return 48;
    case T::kVector6Int32:
    case T::kVector6Uint32:
      return 24;
  }
  return 0;
}

std::string_view rtde_type_name(RtdeType type) {
  return kTypeNames[static_cast<std::size_t>(type)];
}

std::optional<RtdeType> rtde_type_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kTypeNames.size(); ++i) {
    if (kTypeNames[i] == name) {
      return static_cast<RtdeType>(i);
    }
  }
  return std::nullopt;
}

std::optional<RtdeFieldRef> rtde_find_field(std::string_view name) {
  for (std::size_t i = 0; i < kEntries.size(); ++i) {
    const Entry& e = kEntries[i];
    if (e.bank_lo < 0) {
      if (e.name == name) {
        return RtdeFieldRef{static_cast<std::uint16_t>(i), 0, e.type, e.input};
      }
      continue;
    }
    if (name.size() > e.name.size() && name.substr(0, e.name.size()) == e.name) {
      const auto idx = parse_index(name.substr(e.name.size()));
      if (idx && *idx >= e.bank_lo && *idx <= e.bank_hi) {
        return RtdeFieldRef{static_cast<std::uint16_t>(i), static_cast<std::uint8_t>(*idx), e.type,
                            e.input};
      }
    }
  }
  return std::nullopt;
}

std::string_view rtde_entry_name(std::uint16_t entry) {
  return entry < kEntries.size() ? kEntries[entry].name : std::string_view{};
}

std::optional<std::uint16_t> rtde_entry_of(std::string_view base_name) {
  for (std::size_t i = 0; i < kEntries.size(); ++i) {
    if (kEntries[i].name == base_name) {
      return static_cast<std::uint16_t>(i);
    }
  }
  return std::nullopt;
}

}  // namespace labmm::drivers::ur
