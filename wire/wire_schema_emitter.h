#pragma once
// Turns parsed .lcm structs into the C++ header of WireSchemaOf<T> specialisations.

#include <string>
#include <vector>

#include "wire/lcm_schema.h"

namespace hbmpc::wire {

// Throws std::runtime_error for structs the tables cannot describe (no members, more than
// kMaxWireFields members, more than kMaxWireDims dimensions).
std::string EmitWireSchemaHeader(const std::vector<LcmStruct>& structs);

}  // namespace hbmpc::wire
