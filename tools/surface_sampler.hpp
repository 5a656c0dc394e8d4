#pragma once
// The project's scan simulator: area-weighted random samples of analytic surfaces or of a
// triangle mesh, with Gaussian noise and an optional random rotation. Seeded, so runs repeat;
// streamed, so a sample of any size is handed out in batches without being held.
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "convect/core/geometry_types.hpp"
#include "convect/core/progress.hpp"

namespace convect::tools {

struct SampleOptions {
  std::uint64_t points = 100000;
  /// Standard deviation of the Gaussian noise, as a fraction of the bounding-box diagonal.
  double noise = 0;
  bool random_rotation = false;
  std::uint64_t seed = 1;
};

/// The analytic shapes: "sphere" (radius 1), "torus" (radii 1 and 0.35, genus 1),
/// "two-spheres" (concentric, radii 1 and 0.5), "cube" (side 2, sharp edges), "terrain" (the
/// open height field z = 0.15 sin(3x) cos(2y) over [-1, 1]^2, with a square boundary).
const std::vector<std::string>& analytic_shapes();

/// A rotation about the origin, as a row-major 3x3 matrix (the identity by default).
struct Rotation {
  double m[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  core::Vec3 operator()(const core::Vec3& p) const {
    return {m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z, m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z,
            m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z};
  }
};

/// A seeded sample, handed out in batches. It is defined as if drawn at once from one generator
/// seeded with `seed`: every point on the surface, then the noise of every point (its deviation
/// relative to the bounding box of the points on the surface), then the rotation. It is streamed
/// in two passes: the constructor draws it without keeping it, for that box, the rotation and the
/// generator's state where the noise begins; next() draws it again and hands it out. Memory does
/// not depend on the number of points; the points do not depend on the batch sizes.
class SampleStream {
 public:
  /// Samples an analytic shape by name. Throws std::invalid_argument for an unknown name.
  /// `progress` hears of the first pass (stage "sample").
  SampleStream(const std::string& shape, const SampleOptions& options, const core::ProgressCallback& progress = {});
  /// Samples the triangles of `mesh` (which must outlive the stream), each picked with
  /// probability proportional to its area. Throws std::invalid_argument when the mesh has no
  /// triangle of positive area.
  SampleStream(const core::Mesh& mesh, const SampleOptions& options, const core::ProgressCallback& progress = {});
  SampleStream(const SampleStream&) = delete;
  SampleStream& operator=(const SampleStream&) = delete;

  /// Replaces `out` with the next points, at most `max`; returns how many (0 at the end).
  std::size_t next(std::vector<core::Vec3>& out, std::size_t max);

  /// The rotation applied to the points (the identity without `random_rotation`), so that a
  /// mesh can be turned the same way.
  const Rotation& rotation() const { return rotation_; }
  std::uint64_t size() const { return options_.points; }

 private:
  using Rng = std::mt19937_64;
  /// The first pass (see the class comment).
  void draw_once(const core::ProgressCallback& progress);

  SampleOptions options_;
  std::function<core::Vec3(Rng&)> surface_point_;
  std::vector<double> cumulative_area_;  // mesh sources: the running sum of the triangles' areas
  Rng positions_, noise_rng_;
  std::normal_distribution<double> noise_;
  Rotation rotation_;
  std::uint64_t handed_out_ = 0;
};

/// The whole sample of an analytic shape (for tests and small inputs).
std::vector<core::Vec3> sample_shape(const std::string& shape, const SampleOptions& options);

/// The whole sample of a mesh; stores the rotation applied in `rotation` when given.
std::vector<core::Vec3> sample_mesh(const core::Mesh& mesh, const SampleOptions& options,
                                    Rotation* rotation = nullptr);

}  // namespace convect::tools
