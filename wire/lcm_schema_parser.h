#pragma once
// Parses .lcm source text into LcmStruct definitions. Rejects (with file:line) anything outside the
// subset the wire check understands, so a new construct fails the build instead of being skipped.

#include <string>
#include <string_view>
#include <vector>

#include "wire/lcm_schema.h"

namespace hbmpc::wire {

// Throws std::runtime_error("<file>:<line>: <what>") on a syntax error or an unsupported construct
// (nested struct members, enums, dimensions that are not earlier integer members or literals).
std::vector<LcmStruct> ParseLcm(std::string_view text, const std::string& file_name);

// True for the LCM primitive type names (int8_t ... double, boolean, byte, string).
bool IsLcmPrimitive(std::string_view type);
// True for the primitive types that may size an array (int8_t, int16_t, int32_t, int64_t).
bool IsLcmIntegerType(std::string_view type);

}  // namespace hbmpc::wire
