#pragma once
// How thick the sampling noise is against the sample spacing (issue 3, noise). Convection
// interpolates the samples: where the noise is thicker than about half the spacing, the
// samples of one side of the surface scatter across the other's and the result gains handles
// and tears the sampled surface does not have (a 1M triceratops scan with noise of 0.05% of
// the diagonal: Euler -8 instead of 2; thinned by --min-spacing to twice the noise's deviation,
// 2). Both are measured on the k nearest neighbours of spread-out samples: the noise as the
// root mean square residual of the least-squares quadric height over the neighbours' plane (which
// follows the surface's curvature), the spacing as that of k points spread evenly over the disc
// they cover; each the median over the samples, so that sharp places count little
// (delaunay_noise.hpp). Where the noise is thicker than the spacing the neighbourhoods are no
// wider than it and the deviation comes out low (half of it on a 1M triceratops scan at 0.2%).
#include <cstddef>
#include <vector>

#include "convect/core/geometry_types.hpp"

namespace convect::core {

struct NoiseEstimate {
  double deviation = 0;  // of the samples across the surface
  double spacing = 0;    // between neighbouring samples along it
  std::size_t samples = 0;
};

/// The noise thicker than this fraction of the spacing makes handles (measured: README "Noise
/// thicker than the sampling").
inline constexpr double kThickNoise = 0.5;

/// The samples an estimate measures at most, and the neighbours of each.
inline constexpr std::size_t kNoiseSamples = 1000;
inline constexpr int kNoiseNeighbours = 24;

/// What estimate_noise of delaunay_noise.hpp finds on the Delaunay triangulation of `points`
/// (their nearest neighbours found without it); none (no samples) when they do not span three
/// dimensions.
NoiseEstimate estimate_noise(const std::vector<Vec3>& points);

/// Whether the noise is that thick.
inline bool thick_noise(const NoiseEstimate& e) { return e.samples > 0 && e.deviation > kThickNoise * e.spacing; }

}  // namespace convect::core
