#pragma once
// The server's counters and gauges, shared by all sessions, and their Prometheus text form.
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>

#include "convect.pb.h"

namespace convect::server {

struct Metrics {
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
  std::atomic<std::int64_t> sessions_active{0};
  std::atomic<std::uint64_t> sessions_total{0}, sessions_finished{0}, sessions_refused{0};
  std::atomic<std::uint64_t> points{0}, slices{0}, patches{0}, triangles{0};
  std::atomic<std::uint64_t> bytes_received{0}, bytes_sent{0};
  std::atomic<std::int64_t> engine_queue_slices{0}, outgoing_queue_bytes{0}, engine_memory_bytes{0};
  std::array<std::atomic<std::uint64_t>, proto::ErrorCode_ARRAYSIZE> errors{};

  std::string prometheus_text() const;
};

}  // namespace convect::server
