#pragma once
// The LCM type fingerprint, computed from a parsed struct the way lcm-gen computes it. The
// generated wire schemas carry it so that a test can prove the parser read the same layout as
// lcm-gen.

#include <cstdint>

#include "wire/lcm_schema.h"

namespace hbmpc::wire {

// lcm-gen's per-struct hash of member names, primitive type names and dimensions (constants and the
// struct's own name do not take part).
int64_t LcmBaseHash(const LcmStruct& def);

// The value on the wire and returned by T::getHash(): for structs without nested LCM types, the
// base hash rotated left by one bit.
int64_t LcmFingerprint(const LcmStruct& def);

}  // namespace hbmpc::wire
