#pragma once
// What the default does about noise (README "Noise thicker than the sampling" and "Denoising";
// paper 001, introduction: simplification while streaming), from the noise's deviation over the
// sample spacing (core/noise_estimate.hpp): above kDenoiseFrom and up to kDenoiseUpTo the points
// are denoised (each onto the plane of its kDefaultDenoiseNeighbours nearest, slice_source.hpp);
// where the noise is thicker than that, and thicker than half the spacing when denoising is
// off, they are thinned to twice its deviation; elsewhere they are left as they are. Measured
// once, on the first points along the sweep axis, so that a stream can decide before its first
// slice and the in-core run decides the same.
#include <cstddef>
#include <optional>
#include <vector>

#include "convect/core/noise_estimate.hpp"
#include "convect/streaming/stream_types.hpp"

namespace convect::streaming {

/// How many of the first points along the axis the estimate looks at (all of them when fewer).
inline constexpr std::size_t kAutomaticSpacingSamples = 20000;

/// Denoising takes the noise from this deviation over the spacing (below it there is little to
/// take: noise-free scans measure 0.01 to 0.04, and the planes then flatten the curvature more
/// than the noise) up to this one (above it one projection leaves the noise thick, and thinning
/// does better). Measured, README "Denoising".
inline constexpr double kDenoiseFrom = 0.1;
inline constexpr double kDenoiseUpTo = 0.75;
inline constexpr int kDefaultDenoiseNeighbours = 24;

struct AutomaticSpacing {
  core::NoiseEstimate estimate;
  double spacing = 0;  // 0: keep every point
  int denoise = 0;     // the denoising planes' neighbours (0: none)
};

/// The noise on `first`, on which the decision rests: the points whose coordinate along the axis is at most that of the
/// kAutomaticSpacingSamples-th lowest, in any order (first_along() in memory; a sorted stream's
/// first points and the ties of the last). Measured once: thinning a noise slab keeps the points
/// far apart across it too, so the deviation measured on thinned points grows with the spacing
/// (sphere_20k: 0.026 on all, 0.044 at 0.051, 0.060 at 0.089) and measuring again runs away.
core::NoiseEstimate noise_of_first(std::vector<core::Vec3> first);
/// The decision on that estimate; without `may_denoise` (`--denoise 0`, or a K given) it only
/// thins, where the noise is thicker than half the spacing.
AutomaticSpacing automatic_spacing(const core::NoiseEstimate& estimate, bool may_denoise);

/// Those points of `points`.
std::vector<core::Vec3> first_along(const std::vector<core::Vec3>& points, Axis axis);

/// The smoothing's k (core/surface_smoothing.hpp): none for `--raw`; for the default surface
/// `given` (`--smooth K`, 0 for none) or, when not given, core::kDefaultSmoothingNeighbours where
/// the points were thinned by the automatic decision (`decision` with a spacing: thick noise),
/// none elsewhere.
int smoothing_neighbours(core::SurfaceMode mode, const std::optional<int>& given,
                         const std::optional<AutomaticSpacing>& decision);

}  // namespace convect::streaming
