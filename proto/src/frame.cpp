#include "convect/proto/frame.hpp"

#include <zstd.h>

namespace convect::proto {

std::string encode_frame(const google::protobuf::MessageLite& message, bool compress, std::uint32_t max_frame_bytes) {
  std::string payload = message.SerializeAsString();
  if (payload.size() > max_frame_bytes)
    throw ProtocolError(ErrorCode::FRAME_TOO_LARGE, "a message of " + std::to_string(payload.size()) +
                                                        " bytes exceeds the frame limit of " +
                                                        std::to_string(max_frame_bytes));
  std::uint8_t flags = 0;
  if (compress) {
    std::string packed(ZSTD_compressBound(payload.size()), '\0');
    const std::size_t n = ZSTD_compress(packed.data(), packed.size(), payload.data(), payload.size(), 1);
    if (ZSTD_isError(n)) throw ProtocolError(ErrorCode::INTERNAL, std::string("zstd: ") + ZSTD_getErrorName(n));
    packed.resize(n);
    payload.swap(packed);
    flags |= kCompressedFlag;
  }
  std::string frame(kHeaderBytes, '\0');
  const std::uint32_t n = static_cast<std::uint32_t>(payload.size());
  for (int i = 0; i < 4; ++i) frame[i] = static_cast<char>((n >> (8 * i)) & 0xff);
  frame[4] = static_cast<char>(flags);
  return frame + payload;
}

FrameHeader parse_header(const std::array<std::uint8_t, kHeaderBytes>& bytes, std::uint32_t max_frame_bytes,
                         bool compression_allowed) {
  FrameHeader h;
  for (int i = 0; i < 4; ++i) h.length |= std::uint32_t(bytes[i]) << (8 * i);
  if (h.length > max_frame_bytes)
    throw ProtocolError(ErrorCode::FRAME_TOO_LARGE, "a frame of " + std::to_string(h.length) +
                                                        " bytes exceeds the limit of " + std::to_string(max_frame_bytes));
  if (bytes[4] & ~kCompressedFlag)
    throw ProtocolError(ErrorCode::MALFORMED, "unknown frame flags " + std::to_string(bytes[4]));
  h.compressed = (bytes[4] & kCompressedFlag) != 0;
  if (h.compressed && !compression_allowed)
    throw ProtocolError(ErrorCode::MALFORMED, "a compressed frame, but compression was not negotiated");
  return h;
}

void decode_payload(const FrameHeader& header, const std::string& payload, std::uint32_t max_frame_bytes,
                    google::protobuf::MessageLite& out) {
  if (!header.compressed) {
    if (!out.ParseFromString(payload)) throw ProtocolError(ErrorCode::MALFORMED, "a frame that is not a valid message");
    return;
  }
  const unsigned long long size = ZSTD_getFrameContentSize(payload.data(), payload.size());
  if (size == ZSTD_CONTENTSIZE_ERROR || size == ZSTD_CONTENTSIZE_UNKNOWN)
    throw ProtocolError(ErrorCode::MALFORMED, "a compressed frame without a valid zstd header");
  if (size > max_frame_bytes)
    throw ProtocolError(ErrorCode::FRAME_TOO_LARGE, "a frame decompressing to " + std::to_string(size) +
                                                        " bytes exceeds the limit of " + std::to_string(max_frame_bytes));
  std::string plain(size, '\0');
  const std::size_t n = ZSTD_decompress(plain.data(), plain.size(), payload.data(), payload.size());
  if (ZSTD_isError(n) || n != size)
    throw ProtocolError(ErrorCode::MALFORMED, "a compressed frame that does not decompress");
  if (!out.ParseFromString(plain)) throw ProtocolError(ErrorCode::MALFORMED, "a frame that is not a valid message");
}

std::string error_code_name(ErrorCode code) { return ErrorCode_Name(code); }

}  // namespace convect::proto
