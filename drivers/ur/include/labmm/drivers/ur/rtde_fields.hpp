#pragma once
// The RTDE field dictionary: every name the controller knows and its OFFICIAL type. Clients
// decode values by the type they know for a name (they never read the returned type strings),
// so the emulator answers with exactly these types and the driver decodes with them too.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace labmm::drivers::ur {

enum class RtdeType : std::uint8_t {
  kBool,
  kUint8,
  kUint32,
  kUint64,
  kInt32,
  kDouble,
  kVector3d,
  kVector6d,
  kVector6Int32,
  kVector6Uint32,
};

// Wire size of one value of the type.
std::size_t rtde_type_size(RtdeType type);
// The type's name as the controller spells it ("VECTOR6D").
std::string_view rtde_type_name(RtdeType type);
std::optional<RtdeType> rtde_type_from_name(std::string_view name);

// A resolved field: which dictionary entry, and the register index within a bank.
struct RtdeFieldRef {
  std::uint16_t entry = 0;  // index into the dictionary
  std::uint8_t index = 0;   // register number for banks (input_int_register_<index>), else 0
  RtdeType type = RtdeType::kDouble;
  bool input = false;  // may be written by the client (SETUP_INPUTS)
};

// Looks a name up. Input registers can be read as outputs too, as on the controller.
std::optional<RtdeFieldRef> rtde_find_field(std::string_view name);
// The dictionary entry's base name ("actual_q", or the bank prefix "input_int_register_").
std::string_view rtde_entry_name(std::uint16_t entry);
// The dictionary index of a plain (non-bank) name, for switch statements; nullopt if unknown.
std::optional<std::uint16_t> rtde_entry_of(std::string_view base_name);

}  // namespace labmm::drivers::ur
