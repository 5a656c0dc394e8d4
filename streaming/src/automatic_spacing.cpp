#include "convect/streaming/automatic_spacing.hpp"

#include <algorithm>
#include <tuple>

#include "convect/core/surface_smoothing.hpp"

namespace convect::streaming {

core::NoiseEstimate noise_of_first(std::vector<core::Vec3> first) {
  // In one order whatever order they came in: the estimate's samples follow the triangulation's
  // vertex order, which follows the input's.
  std::sort(first.begin(), first.end(),
            [](const core::Vec3& a, const core::Vec3& b) { return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z); });
  return core::estimate_noise(first);
}

AutomaticSpacing automatic_spacing(const core::NoiseEstimate& estimate, bool may_denoise) {
  AutomaticSpacing out;
  out.estimate = estimate;
  const bool measured = estimate.samples > 0 && estimate.spacing > 0;
  if (may_denoise && measured && estimate.deviation > kDenoiseFrom * estimate.spacing &&
      estimate.deviation <= kDenoiseUpTo * estimate.spacing) {
    out.denoise = kDefaultDenoiseNeighbours;
  } else if (core::thick_noise(estimate)) {
    out.spacing = 2 * estimate.deviation;
  }
  return out;
}

std::vector<core::Vec3> first_along(const std::vector<core::Vec3>& points, Axis axis) {
  if (points.size() <= kAutomaticSpacingSamples) return points;
  auto along = [axis](const core::Vec3& p) { return coordinate(p, axis); };
  std::vector<double> coordinates(points.size());
  std::transform(points.begin(), points.end(), coordinates.begin(), along);
  const auto last = coordinates.begin() + (kAutomaticSpacingSamples - 1);
  std::nth_element(coordinates.begin(), last, coordinates.end());
  const double highest = *last;
  std::vector<core::Vec3> out;
  out.reserve(kAutomaticSpacingSamples);
  for (const core::Vec3& p : points)
    if (along(p) <= highest) out.push_back(p);
  return out;
}

int smoothing_neighbours(core::SurfaceMode mode, const std::optional<int>& given,
                         const std::optional<AutomaticSpacing>& decision) {
  if (mode != core::SurfaceMode::surface) return 0;
  if (given) return *given;
  return decision && decision->spacing > 0 ? core::kDefaultSmoothingNeighbours : 0;
}

}  // namespace convect::streaming
