#include "surface_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace convect::tools {
namespace {

using core::Vec3;
using Rng = std::mt19937_64;


Vec3 unit_sphere_point(Rng& rng) {
  std::normal_distribution<double> g;
  for (;;) {
    Vec3 p{g(rng), g(rng), g(rng)};
    const double n = norm(p);
    if (n > 1e-12) return scale(p, 1 / n);
  }
}

/// Area-weighted torus point: uniform angles, accepted with probability (R + r cos v) / (R + r).
Vec3 torus_point(Rng& rng, double R, double r) {
  std::uniform_real_distribution<double> angle(0, 2 * M_PI), u(0, 1);
  for (;;) {
    const double a = angle(rng), b = angle(rng);
    if (u(rng) * (R + r) > R + r * std::cos(b)) continue;
    return {(R + r * std::cos(b)) * std::cos(a), (R + r * std::cos(b)) * std::sin(a), r * std::sin(b)};
  }
}

/// Area-weighted point of the height field z = h(x, y): uniform (x, y), accepted with
/// probability sqrt(1 + |grad h|^2) / its maximum.
Vec3 terrain_point(Rng& rng) {
  std::uniform_real_distribution<double> u(-1, 1), accept(0, 1);
  const double max_stretch = std::sqrt(1 + 0.45 * 0.45 + 0.3 * 0.3);
  for (;;) {
    const double x = u(rng), y = u(rng);
    const double hx = 0.45 * std::cos(3 * x) * std::cos(2 * y), hy = -0.3 * std::sin(3 * x) * std::sin(2 * y);
    if (accept(rng) * max_stretch > std::sqrt(1 + hx * hx + hy * hy)) continue;
    return {x, y, 0.15 * std::sin(3 * x) * std::cos(2 * y)};
  }
}

Vec3 cube_point(Rng& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> face(0, 5);
  const int f = face(rng);
  const double s = (f % 2) ? 1.0 : -1.0, a = u(rng), b = u(rng);
  if (f < 2) return {s, a, b};
  if (f < 4) return {a, s, b};
  return {a, b, s};
}

/// A uniformly random rotation, from a random unit quaternion.
Rotation random_rotation(Rng& rng) {
  std::normal_distribution<double> g;
  double w = g(rng), x = g(rng), y = g(rng), z = g(rng);
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  w /= n, x /= n, y /= n, z /= n;
  return {{{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
           {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
           {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}}};
}

/// The point drawer of an analytic shape, by name.
std::function<Vec3(Rng&)> shape_drawer(const std::string& shape) {
  if (shape == "sphere") return unit_sphere_point;
  if (shape == "torus") return [](Rng& rng) { return torus_point(rng, 1.0, 0.35); };
  if (shape == "two-spheres")  // areas 4 pi and pi: one point in five on the inner sphere
    return [](Rng& rng) {
      const double radius = std::uniform_real_distribution<double>(0, 1)(rng) < 0.8 ? 1.0 : 0.5;
      return scale(unit_sphere_point(rng), radius);
    };
  if (shape == "cube") return cube_point;
  if (shape == "terrain") return terrain_point;
  throw std::invalid_argument("unknown shape '" + shape + "'");
}

}  // namespace

const std::vector<std::string>& analytic_shapes() {
  static const std::vector<std::string> shapes{"sphere", "torus", "two-spheres", "cube", "terrain"};
  return shapes;
}

SampleStream::SampleStream(const std::string& shape, const SampleOptions& options,
                           const core::ProgressCallback& progress)
    : options_(options), surface_point_(shape_drawer(shape)) {
  draw_once(progress);
}

SampleStream::SampleStream(const core::Mesh& mesh, const SampleOptions& options,
                           const core::ProgressCallback& progress)
    : options_(options) {
  cumulative_area_.reserve(mesh.triangles.size());
  double total = 0;
  for (const core::Triangle& t : mesh.triangles) {
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    total += 0.5 * norm(cross(sub(b, a), sub(c, a)));
    cumulative_area_.push_back(total);
  }
  if (!(total > 0)) throw std::invalid_argument("the mesh has no triangle of positive area to sample");
  if (!std::isfinite(total)) throw std::invalid_argument("the mesh's area is too large to sample (it overflows)");
  surface_point_ = [&mesh, this, total](Rng& rng) {
    std::uniform_real_distribution<double> u(0, 1);
    const std::size_t i = std::min<std::size_t>(
        std::upper_bound(cumulative_area_.begin(), cumulative_area_.end(), u(rng) * total) - cumulative_area_.begin(),
        cumulative_area_.size() - 1);
    const core::Triangle& t = mesh.triangles[i];
    // Uniform point in a triangle: reflect (s, t) outside the unit simplex back into it.
    double s = u(rng), w = u(rng);
    if (s + w > 1) s = 1 - s, w = 1 - w;
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    return add(a, add(scale(sub(b, a), s), scale(sub(c, a), w)));
  };
  draw_once(progress);
}

void SampleStream::draw_once(const core::ProgressCallback& progress) {
  positions_ = Rng(options_.seed);
  if (options_.points == 0) return;
  Rng rng(options_.seed);
  Vec3 lo = surface_point_(rng), hi = lo;
  for (std::uint64_t i = 1; i < options_.points; ++i) {
    const Vec3 p = surface_point_(rng);
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    if (progress && i % 65536 == 0) progress({"sample", i, options_.points});
  }
  if (progress) progress({"sample", options_.points, options_.points});
  noise_rng_ = rng;
  if (options_.noise > 0) {
    noise_ = std::normal_distribution<double>(0, options_.noise * norm(sub(hi, lo)));
    std::normal_distribution<double> skip = noise_;
    for (std::uint64_t i = 0; i < 3 * options_.points; ++i) skip(rng);
  }
  if (options_.random_rotation) rotation_ = random_rotation(rng);
}

std::size_t SampleStream::next(std::vector<Vec3>& out, std::size_t max) {
  out.clear();
  for (; out.size() < max && handed_out_ < options_.points; ++handed_out_) {
    Vec3 p = surface_point_(positions_);
    if (options_.noise > 0) {
      const double dx = noise_(noise_rng_), dy = noise_(noise_rng_), dz = noise_(noise_rng_);
      p = add(p, {dx, dy, dz});
    }
    out.push_back(options_.random_rotation ? rotation_(p) : p);
  }
  return out.size();
}

namespace {

template <class Source>
std::vector<Vec3> whole_sample(const Source& source, const SampleOptions& options, Rotation* rotation) {
  SampleStream stream(source, options);
  std::vector<Vec3> points, batch;
  points.reserve(options.points);
  while (stream.next(batch, 1u << 16) > 0) points.insert(points.end(), batch.begin(), batch.end());
  if (rotation) *rotation = stream.rotation();
  return points;
}

}  // namespace

std::vector<Vec3> sample_shape(const std::string& shape, const SampleOptions& options) {
  return whole_sample(shape, options, nullptr);
}

std::vector<Vec3> sample_mesh(const core::Mesh& mesh, const SampleOptions& options, Rotation* rotation) {
  return whole_sample(mesh, options, rotation);
}

}  // namespace convect::tools
