#pragma once
// The project's scan simulator: area-weighted random samples of analytic surfaces or of a
// triangle mesh, with Gaussian noise and an optional random rotation. Seeded, so runs repeat.
#include <cstdint>
#include <string>
#include <vector>

#include "convect/core/geometry_types.hpp"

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

/// Samples an analytic shape by name. Throws std::invalid_argument for an unknown name.
std::vector<core::Vec3> sample_shape(const std::string& shape, const SampleOptions& options);

/// A rotation about the origin, as a row-major 3x3 matrix (the identity by default).
struct Rotation {
  double m[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  core::Vec3 operator()(const core::Vec3& p) const {
    return {m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z, m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z,
            m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z};
  }
};

/// Samples the triangles of `mesh`, each picked with probability proportional to its area.
/// When `rotation` is given, stores there the rotation applied to the samples (the identity
/// without `random_rotation`), so that the mesh itself can be turned the same way. Throws
/// std::invalid_argument when the mesh has no triangle of positive area.
std::vector<core::Vec3> sample_mesh(const core::Mesh& mesh, const SampleOptions& options,
                                    Rotation* rotation = nullptr);

}  // namespace convect::tools
