#include "wire/lcm_fingerprint.h"

#include <string>

namespace hbmpc::wire {
namespace {

// lcm-gen mixes with a signed 64-bit value, an arithmetic right shift and a signed char; the same
// arithmetic is done here on uint64_t (two's complement) so no step is undefined.
uint64_t Mix(uint64_t v, int8_t c) {
  const uint64_t arithmetic_shift = (v >> 55) | ((v >> 63) != 0 ? ~uint64_t{0} << 9 : uint64_t{0});
  return ((v << 8) ^ arithmetic_shift) + static_cast<uint64_t>(static_cast<int64_t>(c));
}

uint64_t MixString(uint64_t v, const std::string& s) {
  v = Mix(v, static_cast<int8_t>(s.size()));
  for (const char c : s) v = Mix(v, static_cast<int8_t>(c));
  return v;
}

}  // namespace

int64_t LcmBaseHash(const LcmStruct& def) {
  uint64_t v = 0x12345678;
  for (const LcmMember& member : def.members) {
    v = MixString(v, member.name);
    v = MixString(v, member.type);
    v = Mix(v, static_cast<int8_t>(member.dimensions.size()));
    for (const LcmDimension& dim : member.dimensions) {
      v = Mix(v, dim.is_variable ? 1 : 0);
      v = MixString(v, dim.size);
    }
  }
  return static_cast<int64_t>(v);
}

int64_t LcmFingerprint(const LcmStruct& def) {
  const uint64_t base = static_cast<uint64_t>(LcmBaseHash(def));
  return static_cast<int64_t>((base << 1) | (base >> 63));
}

}  // namespace hbmpc::wire
