#pragma once
// Wire layout of one LCM struct, as tables the wire check walks. The tables for the project's types
// are generated at build time from the .lcm files (lcm_schema_gen), into
// "hbmpc_msgs/wire_schemas.h".

#include <array>
#include <cstdint>

namespace hbmpc::wire {

enum class WireType : uint8_t {
  kInt8,
  kInt16,
  kInt32,
  kInt64,
  kFloat,
  kDouble,
  kBoolean,
  kByte,
  kString,
};

// Deeper arrays are rejected by the generator; the project uses at most three dimensions.
inline constexpr int kMaxWireDims = 4;
// The check keeps every scalar integer of a message on the stack to resolve counts.
inline constexpr int kMaxWireFields = 128;

struct WireDim {
  // A variable dimension takes its count from the earlier scalar integer field `value` (an index
  // into WireSchema::fields); a fixed one has `value` elements.
  bool is_variable = false;
  int32_t value = 0;
};

struct WireField {
  const char* name = "";
  WireType type = WireType::kInt8;
  int num_dims = 0;
  std::array<WireDim, kMaxWireDims> dims{};
};

struct WireSchema {
  const char* type_name = "";  // "package.struct"
  // Fingerprint computed from the parsed .lcm file; equals T::getHash() unless the parser and
  // lcm-gen disagree about the layout (tests/lcmtypes checks this).
  int64_t fingerprint = 0;
  const WireField* fields = nullptr;
  int num_fields = 0;
};

// Specialised for every generated type T with `static constexpr WireSchema kSchema`.
template <class T>
struct WireSchemaOf;

}  // namespace hbmpc::wire
