#pragma once
// Validates an encoded LCM message against its type's wire layout before it is decoded.
//
// lcm-gen's C++ decode() sizes every vector from the declared count before it checks that the
// buffer holds that many elements, so one hostile count (nq = 2^31-1, or the outer count of a 2-D
// array whose rows are empty) makes it allocate gigabytes. CheckWire walks the buffer with the
// generated schema of T and touches only a fixed amount of memory, whatever the counts say.

#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "hbmpc_msgs/wire_schemas.h"
#include "wire/wire_schema.h"

namespace hbmpc::wire {

enum class WireError {
  kOk,
  kTruncated,              // the buffer ends inside a scalar or a count
  kFingerprintMismatch,    // the 8-byte hash is not T's
  kSchemaMismatch,         // the generated table is not T's layout (a build problem)
  kNegativeCount,          // an array count or a string length is negative
  kCountExceedsRemaining,  // count x element size is more than the bytes left
  kTooManyRows,            // a multi-dim array declares more rows than the buffer has bytes
  kBadString,              // a string lacks its NUL terminator or has a NUL inside it
  kTrailingBytes,          // bytes left over after the last field
  kDecodeFailed,           // lcm-gen's decode refused the buffer or threw
};

// Short stable names ("truncated", "count_exceeds_remaining", ...) for logs and counters.
std::string_view WireErrorName(WireError error);

struct WireCheck {
  WireError error = WireError::kOk;
  // WireErrorName(error), kept as a string for log lines and counter names.
  std::string reason = "ok";
  // Where and why, e.g. "hbmpc_msgs.plan_t.actions: 24 x 19 x 8 bytes at offset 97, 40 left".
  std::string detail;

  bool ok() const { return error == WireError::kOk; }

  static WireCheck Failure(WireError error, std::string detail) {
    return {error, std::string(WireErrorName(error)), std::move(detail)};
  }
};

// The untyped check: `expected_hash` is the fingerprint the caller's type has (T::getHash()).
WireCheck CheckWireAgainst(const WireSchema& schema, int64_t expected_hash, const void* buf,
                           int len);

template <class T>
WireCheck CheckWire(const void* buf, int len) {
  return CheckWireAgainst(WireSchemaOf<T>::kSchema, T::getHash(), buf, len);
}

// Checks, then decodes. Returns nullopt (and the reason in *why, when given) if the check fails or
// decode() fails or throws; *why is set to an ok WireCheck on success.
template <class T>
std::optional<T> DecodeChecked(const void* buf, int len, WireCheck* why) {
  WireCheck check = CheckWire<T>(buf, len);
  std::optional<T> message;
  if (check.ok()) {
    try {
      message.emplace();
      const int used = message->decode(buf, 0, len);
      if (used != len) {
        message.reset();
        check = WireCheck::Failure(
            WireError::kDecodeFailed,
            "decode returned " + std::to_string(used) + " for " + std::to_string(len) + " bytes");
      }
    } catch (const std::exception& e) {
      message.reset();
      check =
          WireCheck::Failure(WireError::kDecodeFailed, std::string("decode threw: ") + e.what());
    } catch (...) {
      message.reset();
      check = WireCheck::Failure(WireError::kDecodeFailed, "decode threw a non-standard exception");
    }
  }
  if (why != nullptr) *why = std::move(check);
  return message;
}

}  // namespace hbmpc::wire
