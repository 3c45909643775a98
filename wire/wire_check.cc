#include "wire/wire_check.h"

#include <array>
#include <cinttypes>
#include <cstdio>
#include <cstring>

namespace hbmpc::wire {
namespace {

// Smallest encoding of one string: the int32 length and the NUL terminator.
constexpr int64_t kMinStringBytes = 5;

int64_t ElementBytes(WireType type) {
  switch (type) {
    case WireType::kInt8:
    case WireType::kBoolean:
    case WireType::kByte:
      return 1;
    case WireType::kInt16:
      return 2;
    case WireType::kInt32:
    case WireType::kFloat:
      return 4;
    case WireType::kInt64:
    case WireType::kDouble:
      return 8;
    case WireType::kString:
      return kMinStringBytes;
  }
  return 1;
}

bool IsInteger(WireType type) {
  return type == WireType::kInt8 || type == WireType::kInt16 || type == WireType::kInt32 ||
         type == WireType::kInt64;
}

std::string Hex(int64_t value) {
  char text[24];
  std::snprintf(text, sizeof(text), "0x%016" PRIx64, static_cast<uint64_t>(value));
  return text;
}

class Walker {
 public:
  Walker(const WireSchema& schema, const uint8_t* data, int64_t len)
      : schema_(schema), data_(data), len_(len) {}

  WireCheck Run(int64_t expected_hash) {
    if (schema_.fingerprint != expected_hash) {
      return Fail(WireError::kSchemaMismatch, nullptr,
                  "generated table fingerprint " + Hex(schema_.fingerprint) + " != type's " +
                      Hex(expected_hash));
    }
    if (len_ < 8) {
      return Fail(WireError::kTruncated, nullptr,
                  std::to_string(len_) + " bytes, shorter than the fingerprint");
    }
    const int64_t hash = ReadSigned(8);
    if (hash != expected_hash) {
      return Fail(WireError::kFingerprintMismatch, nullptr,
                  "hash " + Hex(hash) + ", expected " + Hex(expected_hash));
    }
    for (int i = 0; i < schema_.num_fields; ++i) {
      WireCheck check = Field(i);
      if (!check.ok()) return check;
    }
    if (pos_ != len_) {
      return Fail(WireError::kTrailingBytes, nullptr,
                  std::to_string(len_ - pos_) + " bytes after the last field at offset " +
                      std::to_string(pos_));
    }
    return {};
  }

 private:
  WireCheck Field(int index) {
    const WireField& field = schema_.fields[index];
    if (field.num_dims == 0) {
      if (field.type == WireType::kString) return String(field);
      const int64_t size = ElementBytes(field.type);
      if (Remaining() < size) {
        return Fail(WireError::kTruncated, &field,
                    "needs " + std::to_string(size) + " bytes at offset " + std::to_string(pos_) +
                        ", " + std::to_string(Remaining()) + " left");
      }
      if (IsInteger(field.type)) {
        integers_[static_cast<size_t>(index)] = ReadSigned(static_cast<int>(size));
      } else {
        pos_ += size;
      }
      return {};
    }
    return Array(field);
  }

  WireCheck Array(const WireField& field) {
    std::array<int64_t, kMaxWireDims> counts{};
    for (int d = 0; d < field.num_dims; ++d) {
      const WireDim& dim = field.dims[static_cast<size_t>(d)];
      counts[static_cast<size_t>(d)] =
          dim.is_variable ? integers_[static_cast<size_t>(dim.value)] : dim.value;
      if (counts[static_cast<size_t>(d)] < 0) {
        const std::string source =
            dim.is_variable ? schema_.fields[dim.value].name : std::string("fixed size");
        return Fail(WireError::kNegativeCount, &field,
                    "dimension " + std::to_string(d) + " (" + source +
                        ") = " + std::to_string(counts[static_cast<size_t>(d)]));
      }
    }

    // The decoder allocates one vector per row of every outer dimension even when the rows hold
    // no bytes (e.g. qpos_ref[num_feedback_knots][0]), so rows are bounded by the buffer length.
    int64_t rows = 1;
    for (int d = 0; d + 1 < field.num_dims && rows > 0; ++d) {
      const int64_t count = counts[static_cast<size_t>(d)];
      if (count > 0 && rows > len_ / count) {
        return Fail(WireError::kTooManyRows, &field,
                    "more than " + std::to_string(len_) + " rows (dimension " + std::to_string(d) +
                        " = " + std::to_string(count) + ") in a " + std::to_string(len_) +
                        "-byte message");
      }
      rows *= count;
    }

    const int64_t inner = counts[static_cast<size_t>(field.num_dims - 1)];
    const int64_t element_bytes = ElementBytes(field.type);
    if (rows > 0 && inner > 0 && inner > Remaining() / (rows * element_bytes)) {
      return Fail(WireError::kCountExceedsRemaining, &field,
                  std::to_string(rows) + " x " + std::to_string(inner) + " x " +
                      (field.type == WireType::kString ? std::string(">=") : std::string()) +
                      std::to_string(element_bytes) + " bytes at offset " + std::to_string(pos_) +
                      ", " + std::to_string(Remaining()) + " left");
    }
    const int64_t elements = rows * inner;
    if (field.type != WireType::kString) {
      pos_ += elements * element_bytes;
      return {};
    }
    for (int64_t e = 0; e < elements; ++e) {
      WireCheck check = String(field);
      if (!check.ok()) return check;
    }
    return {};
  }

  WireCheck String(const WireField& field) {
    if (Remaining() < 4) {
      return Fail(WireError::kTruncated, &field,
                  "string length at offset " + std::to_string(pos_) + ", " +
                      std::to_string(Remaining()) + " bytes left");
    }
    const int64_t length = ReadSigned(4);
    if (length < 0) {
      return Fail(WireError::kNegativeCount, &field, "string length " + std::to_string(length));
    }
    if (length > Remaining()) {
      return Fail(WireError::kCountExceedsRemaining, &field,
                  "string of " + std::to_string(length) + " bytes at offset " +
                      std::to_string(pos_) + ", " + std::to_string(Remaining()) + " left");
    }
    // lcm-gen encodes with strlen but sizes with std::string::size(): a NUL inside a decoded string
    // would make the re-encoding shorter than its announced size. The terminator must be there.
    const uint8_t* text = data_ + pos_;
    if (length == 0 || text[length - 1] != 0 ||
        std::memchr(text, 0, static_cast<size_t>(length - 1)) != nullptr) {
      return Fail(WireError::kBadString, &field,
                  "string of " + std::to_string(length) + " bytes at offset " +
                      std::to_string(pos_) + " is not one NUL-terminated text");
    }
    pos_ += length;
    return {};
  }

  int64_t Remaining() const { return len_ - pos_; }

  // Big-endian two's complement of `bytes` bytes, sign-extended.
  int64_t ReadSigned(int bytes) {
    uint64_t value = 0;
    for (int b = 0; b < bytes; ++b) value = (value << 8) | data_[pos_ + b];
    pos_ += bytes;
    const int unused_bits = 64 - 8 * bytes;
    if (unused_bits > 0 && (value >> (8 * bytes - 1)) != 0) value |= ~uint64_t{0} << (8 * bytes);
    return static_cast<int64_t>(value);
  }

  WireCheck Fail(WireError error, const WireField* field, const std::string& what) const {
    std::string where = schema_.type_name;
    if (field != nullptr) where += std::string(".") + field->name;
    return WireCheck::Failure(error, where + ": " + what);
  }

  const WireSchema& schema_;
  const uint8_t* data_;
  int64_t len_;
  int64_t pos_ = 0;
  std::array<int64_t, kMaxWireFields> integers_{};
};

}  // namespace

std::string_view WireErrorName(WireError error) {
  switch (error) {
    case WireError::kOk:
      return "ok";
    case WireError::kTruncated:
      return "truncated";
    case WireError::kFingerprintMismatch:
      return "fingerprint_mismatch";
    case WireError::kSchemaMismatch:
      return "schema_mismatch";
    case WireError::kNegativeCount:
      return "negative_count";
    case WireError::kCountExceedsRemaining:
      return "count_exceeds_remaining";
    case WireError::kTooManyRows:
      return "too_many_rows";
    case WireError::kBadString:
      return "bad_string";
    case WireError::kTrailingBytes:
      return "trailing_bytes";
    case WireError::kDecodeFailed:
      return "decode_failed";
  }
  return "unknown";
}

WireCheck CheckWireAgainst(const WireSchema& schema, int64_t expected_hash, const void* buf,
                           int len) {
  if (buf == nullptr && len > 0) return WireCheck::Failure(WireError::kTruncated, "null buffer");
  return Walker(schema, static_cast<const uint8_t*>(buf), len < 0 ? -1 : len).Run(expected_hash);
}

}  // namespace hbmpc::wire
