#include "automatic_spacing.hpp"

#include "convect/streaming/slice_source.hpp"

namespace convect::tools {
namespace {

/// The first kAutomaticSpacingSamples points of INPUT along the axis.
std::vector<core::Vec3> first_points(const SharedFlags& f, const std::string& input, const core::ProgressCallback& progress) {
  SharedFlags all = f;
  all.min_spacing = 0;
  streaming::SliceSource source(slice_source_options(all, input), progress);
  std::vector<core::Vec3> points;
  streaming::Slice slice;
  while (points.size() < kAutomaticSpacingSamples && source.next(slice))
    points.insert(points.end(), slice.points.begin(), slice.points.end());
  if (points.size() > kAutomaticSpacingSamples) points.resize(kAutomaticSpacingSamples);
  return points;
}

}  // namespace

double automatic_min_spacing(const SharedFlags& f, const std::string& input, const core::ProgressCallback& progress,
                             core::NoiseEstimate& estimate) {
  // Once: thinning a noise slab keeps the points far apart across it too, so the deviation
  // measured on thinned points grows with the spacing (sphere_20k: 0.026 on all, 0.044 at 0.051,
  // 0.060 at 0.089) and taking it again runs away.
  estimate = core::estimate_noise(first_points(f, input, progress));
  return core::thick_noise(estimate) ? 2 * estimate.deviation : 0;
}

}  // namespace convect::tools
