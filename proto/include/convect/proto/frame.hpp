#pragma once
// Framing of the Convect protocol (see proto/convect.proto): a 4-byte little-endian payload
// length, a flags byte (bit 0: zstd-compressed), then the payload. Both sides enforce a maximum
// frame size on the length before reading the payload, and on the decompressed size.
#include <array>
#include <cstdint>
#include <string>

#include <google/protobuf/message_lite.h>

#include "convect.pb.h"
#include "convect/core/error.hpp"

namespace convect::proto {

constexpr std::size_t kHeaderBytes = 5;
constexpr std::uint8_t kCompressedFlag = 1;
/// The limit before Accepted announces another one.
constexpr std::uint32_t kDefaultMaxFrameBytes = 16u << 20;

/// A frame or message that breaks the protocol; `code` is what the peer is told.
class ProtocolError : public core::Error {
 public:
  ProtocolError(ErrorCode code, const std::string& message) : core::Error(message), code_(code) {}
  ErrorCode code() const { return code_; }

 private:
  ErrorCode code_;
};

struct FrameHeader {
  std::uint32_t length = 0;
  bool compressed = false;
};

/// The frame of `message`, compressed when `compress` (zstd level 1). Throws ProtocolError
/// (FRAME_TOO_LARGE) when the payload would exceed `max_frame_bytes`.
std::string encode_frame(const google::protobuf::MessageLite& message, bool compress, std::uint32_t max_frame_bytes);

/// Parses a header. Throws ProtocolError: FRAME_TOO_LARGE for a length above `max_frame_bytes`,
/// MALFORMED for unknown flag bits or compression that was not negotiated.
FrameHeader parse_header(const std::array<std::uint8_t, kHeaderBytes>& bytes, std::uint32_t max_frame_bytes,
                         bool compression_allowed);

/// Decodes a payload into `out`. Throws ProtocolError: MALFORMED for a payload that does not
/// decompress or parse, FRAME_TOO_LARGE for one that decompresses beyond `max_frame_bytes`.
void decode_payload(const FrameHeader& header, const std::string& payload, std::uint32_t max_frame_bytes,
                    google::protobuf::MessageLite& out);

/// A human-readable name of an error code ("BAD_SLICE").
std::string error_code_name(ErrorCode code);

}  // namespace convect::proto
