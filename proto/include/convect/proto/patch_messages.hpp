#pragma once
// Conversions between the engine's types (convect/streaming) and the protocol's messages.
#include <string>

#include "convect.pb.h"
#include "convect/streaming/stream_types.hpp"

namespace convect::proto {

/// The OpenStream a client sends for these options.
OpenStream open_message(const streaming::StreamOptions& options, const std::string& client_name, bool compress);
/// The engine options an OpenStream asks for. Throws ProtocolError: UNSUPPORTED_VERSION,
/// BAD_PARAMETERS (no box, a box that is empty or not finite, parameters out of range).
streaming::StreamOptions stream_options(const OpenStream& open);
/// The parameters in effect, defaults filled in (for Accepted).
Parameters effective_parameters(const streaming::StreamOptions& options);

void to_message(const streaming::Patch& patch, std::uint64_t completed_sequence, Patch& out);
/// Throws ProtocolError (MALFORMED) for arrays of inconsistent lengths.
streaming::Patch from_message(const Patch& message);

void to_message(const streaming::StreamStats& stats, double seconds, StreamFigures& out);

}  // namespace convect::proto
