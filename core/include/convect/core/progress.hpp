#pragma once
// Progress reporting: long stages call a caller-provided callback; the library never prints.
#include <cstdint>
#include <functional>

namespace convect::core {

/// One progress update: `done` of `total` units of stage `stage` (e.g. "delaunay", points).
struct Progress {
  const char* stage;
  std::uint64_t done;
  std::uint64_t total;
};

/// Called from the working thread every few tens of thousands of units; must be cheap.
using ProgressCallback = std::function<void(const Progress&)>;

}  // namespace convect::core
