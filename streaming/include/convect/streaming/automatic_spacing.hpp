#pragma once
// The spacing thinning takes by default (README "Noise thicker than the sampling"; paper 001,
// introduction: simplification while streaming): where the noise is thicker than half the
// sample spacing (core/noise_estimate.hpp) the points are thinned to twice its deviation, else
// none is dropped. Measured once, on the first points along the sweep axis, so that a stream
// can decide before its first slice and the in-core run decides the same.
#include <cstddef>
#include <optional>
#include <vector>

#include "convect/core/noise_estimate.hpp"
#include "convect/streaming/stream_types.hpp"

namespace convect::streaming {

/// How many of the first points along the axis the estimate looks at (all of them when fewer).
inline constexpr std::size_t kAutomaticSpacingSamples = 20000;

struct AutomaticSpacing {
  core::NoiseEstimate estimate;
  double spacing = 0;  // 0: keep every point
};

/// The noise on `first`, on which the decision rests: the points whose coordinate along the axis is at most that of the
/// kAutomaticSpacingSamples-th lowest, in any order (first_along() in memory; a sorted stream's
/// first points and the ties of the last). Measured once: thinning a noise slab keeps the points
/// far apart across it too, so the deviation measured on thinned points grows with the spacing
/// (sphere_20k: 0.026 on all, 0.044 at 0.051, 0.060 at 0.089) and measuring again runs away.
core::NoiseEstimate noise_of_first(std::vector<core::Vec3> first);
/// The decision on that estimate.
AutomaticSpacing automatic_spacing(const core::NoiseEstimate& estimate);

/// Those points of `points`.
std::vector<core::Vec3> first_along(const std::vector<core::Vec3>& points, Axis axis);

/// The smoothing's k (core/surface_smoothing.hpp): none for `--raw`; for the default surface
/// `given` (`--smooth K`, 0 for none) or, when not given, core::kDefaultSmoothingNeighbours where
/// the points were thinned by the automatic decision (`decision` with a spacing: thick noise),
/// none elsewhere.
int smoothing_neighbours(core::SurfaceMode mode, const std::optional<int>& given,
                         const std::optional<AutomaticSpacing>& decision);

}  // namespace convect::streaming
