#pragma once
// `--min-spacing auto` (README "Noise thicker than the sampling"): the spacing to thin a point
// file to so that its noise is no thicker than half the spacing (core/noise_estimate.hpp).
#include <string>

#include "convect/core/noise_estimate.hpp"
#include "convect/core/progress.hpp"
#include "shared_flags.hpp"

namespace convect::tools {

/// 0 when the noise of INPUT is thin enough (core::thick_noise) on its first
/// kAutomaticSpacingSamples points along the axis; else twice the deviation measured there.
/// `estimate` receives the estimate. The same file and flags give the same spacing in-core,
/// streamed and replayed.
double automatic_min_spacing(const SharedFlags& f, const std::string& input, const core::ProgressCallback& progress,
                             core::NoiseEstimate& estimate);

inline constexpr std::size_t kAutomaticSpacingSamples = 20000;

}  // namespace convect::tools
