#pragma once
// The noise estimate (noise_estimate.hpp) on the samples of a Delaunay triangulation, whose
// graph gives their nearest neighbours (delaunay_k_nearest.hpp).
#include <cstddef>

#include "convect/core/delaunay.hpp"
#include "convect/core/noise_estimate.hpp"

namespace convect::core {

/// Measured on up to `samples` vertices of `dt` taken evenly in its vertex order, each with its
/// `k` nearest other samples (scaffolding points are no samples); none with fewer than k + 1.
NoiseEstimate estimate_noise(const Delaunay& dt, std::size_t samples = kNoiseSamples, int k = kNoiseNeighbours);

}  // namespace convect::core
