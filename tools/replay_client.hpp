#pragma once
// `convect-replay`'s work: a point file played to convectd slice by slice, as a scanner would
// send it, while the patches coming back are written to a mesh file.
#include <cstdint>
#include <functional>
#include <string>

#include "convect/core/progress.hpp"
#include "shared_flags.hpp"

namespace convect::tools {

/// What the replay has done so far, after each slice sent.
struct ReplayProgress {
  std::uint64_t points_sent = 0, points_total = 0;  // total: 0 when unknown (a given box)
  std::uint64_t patches_received = 0, slices_processed = 0;
  double last_lag_s = 0;  // of the last slice the server reported processed
};

struct ReplayOptions {
  std::string address;  // HOST:PORT
  std::string input, output;
  SharedFlags flags;
  /// Points per second to send at; 0: as fast as the server accepts them.
  double rate = 0;
  bool compress = false;
  /// Seconds of silence from the server after which the replay fails.
  double timeout_s = 600;
  std::string client_name = "convect-replay";
  std::function<void(const ReplayProgress&)> on_progress;
};

struct ReplayStats {
  std::uint64_t points = 0, slices = 0, patches = 0, triangles = 0;
  std::uint64_t bytes_sent = 0, bytes_received = 0;
  std::uint64_t server_peak_vertices = 0, server_evicted_vertices = 0;
  std::uint64_t server_lag_median = 0, server_lag_max = 0;  // emission lag in slices (StreamStats)
  std::uint64_t server_memory_bytes = 0;  // the session engine's estimated memory at the end
  /// From a slice sent to the server's report that it was processed (its patches came before).
  double lag_median_s = 0, lag_p99_s = 0, lag_max_s = 0;
  double prepare_seconds = 0;  // first pass and sort
  double stream_seconds = 0;   // from OpenStream to Summary
};

/// Replays `o.input` to the server into `o.output`. Throws core::InputError for the input,
/// core::Error for the connection and for an Error from the server (its code and message);
/// nothing is left under `o.output` on failure. `progress` hears "first pass" and "sort"
/// (bytes); `o.on_progress` hears of each slice sent.
ReplayStats replay(const ReplayOptions& o, const core::ProgressCallback& progress);

}  // namespace convect::tools
