#pragma once
// Denoising ahead of the triangulation (issue 3, "Noise"): each sample moves to the least-squares
// plane of its k nearest samples within a radius (core::fit_plane), the middle of the
// noise band there. Where the noise is a fair part of the sample spacing, convection from both
// sides of an open sheet meets inside the band and tears the sheet into pieces (the 100k shark
// scan at 0.2% noise: 3,189 components); on the projected samples the band is a few times thinner.
//
// A stage of the slice source, so that in-core and streamed runs take the same points: the
// samples come in sweep order, and a sample is projected once every sample within the radius has
// arrived; the projected ones leave in sweep order of their new positions, each once no later
// projection can land below it (a projection moves a sample by at most the radius). Memory follows
// a band a few radii wide.
#include <cstdint>
#include <deque>
#include <queue>
#include <utility>
#include <vector>

#include "convect/core/geometry_types.hpp"
#include "convect/streaming/stream_types.hpp"

namespace convect::streaming {

class PlaneProjection {
 public:
  /// `neighbours` in [3, 64] (the sample itself counts), `radius` > 0. A sample whose neighbours
  /// spread farther than `max_spread` (root mean square) from their plane stays where it is:
  /// there they lie on two sides of a part thinner than the neighbourhood, which the plane
  /// would flatten, not in one noise band.
  /// The planes are fitted on `threads` threads (1 or 2).
  PlaneProjection(int neighbours, double radius, double max_spread, Axis axis, int threads);

  /// Takes the next sample, `id` its position in the input; samples come in non-decreasing order
  /// along the axis.
  void push(const core::Vec3& p, std::uint32_t id);
  /// No sample follows: every one held is projected.
  void finish();
  /// The next projected sample, when it is certain: false until more samples are pushed (or
  /// finish() is called).
  bool pop(core::Vec3& p, std::uint32_t& id);
  /// The threads the planes are fitted on from the next round on (1 or 2, else InvalidInput).
  void set_threads(int threads);

 private:
  struct Sample {
    core::Vec3 p;
    std::uint32_t id;
  };
  struct Later {
    bool operator()(const Sample& a, const Sample& b) const;
    Axis axis;
  };
  /// Projects the samples whose neighbourhoods have all arrived (all when `all`).
  void project(bool all);
  double along(const core::Vec3& p) const { return coordinate(p, axis_); }

  int neighbours_;
  double radius_;
  double max_spread_;
  Axis axis_;
  int threads_;
  /// Samples as they came: `window_[0, unprojected_)` projected, kept while a later one may
  /// need them as neighbours.
  std::deque<Sample> window_;
  std::size_t unprojected_ = 0;
  /// Half the samples waiting that start the next round (plane_projection.cpp).
  std::size_t round_;
  /// Projected samples not given out yet, the lowest along the axis on top.
  std::priority_queue<Sample, std::vector<Sample>, Later> out_;
  bool finished_ = false;
};

}  // namespace convect::streaming
