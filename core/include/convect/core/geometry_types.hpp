#pragma once
// Plain value types shared by file I/O and the engine. They carry no CGAL dependency so that
// I/O code and its users compile fast.
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace convect::core {

/// A point or a vector in R^3, in the input's own units.
struct Vec3 {
  double x = 0, y = 0, z = 0;
  friend bool operator==(const Vec3& a, const Vec3& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }
  friend bool operator!=(const Vec3& a, const Vec3& b) { return !(a == b); }
};

inline Vec3 add(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 sub(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 scale(const Vec3& a, double s) { return {a.x * s, a.y * s, a.z * s}; }
inline double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

/// A triangle as three vertex indices; its normal follows the right-hand rule (v0, v1, v2).
using Triangle = std::array<std::uint32_t, 3>;

/// A triangle mesh. `normals` is either empty or holds one normal per vertex.
struct Mesh {
  std::vector<Vec3> vertices;
  std::vector<Vec3> normals;
  std::vector<Triangle> triangles;
};

}  // namespace convect::core
