#pragma once
// Wall-clock figures for the stages' seconds in the statistics (steady clock: never set back).
#include <chrono>

namespace convect::core {

using Clock = std::chrono::steady_clock;

/// Seconds from `t0` to now.
inline double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// Adds the seconds `work` takes to `total`.
template <class Work>
void timed(double& total, Work&& work) {
  const Clock::time_point start = Clock::now();
  work();
  total += seconds_since(start);
}

}  // namespace convect::core
