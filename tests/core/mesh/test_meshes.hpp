#pragma once
// Small meshes with known figures, for the mesh tests.
#include <cmath>

#include "convect/core/geometry_types.hpp"

namespace convect::core {

/// The unit corner tetrahedron, oriented outward: volume 1/6.
inline Mesh tetrahedron(Vec3 offset = {0, 0, 0}) {
  Mesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (Vec3& v : m.vertices) v = {v.x + offset.x, v.y + offset.y, v.z + offset.z};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

/// A torus as an n by m grid of quads, each split in two, oriented outward.
inline Mesh grid_torus(int n, int m) {
  Mesh t;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double a = 2 * M_PI * i / n, b = 2 * M_PI * j / m;
      t.vertices.push_back({(1 + 0.3 * std::cos(b)) * std::cos(a), (1 + 0.3 * std::cos(b)) * std::sin(a), 0.3 * std::sin(b)});
    }
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>(((i + n) % n) * m + (j + m) % m); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      t.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return t;
}

/// grid_torus(8, 6) with its tube squeezed to an edge: in rings 0 and 1 the outer vertex (j = 0)
/// moves to the tube's center and the inner one (j = 3) is glued to it, so that four triangles
/// share the edge between the two centers and one fan at each center holds them all. With
/// `torn`, one of the four goes (a triangular hole). Vertices 3 and 9 are left unused.
inline Mesh pinched_torus(bool torn) {
  Mesh t = grid_torus(8, 6);
  for (std::uint32_t i = 0; i < 2; ++i) {
    const double a = 2 * M_PI * i / 8;
    t.vertices[6 * i] = {std::cos(a), std::sin(a), 0};
    for (Triangle& tri : t.triangles)
      for (std::uint32_t& v : tri)
        if (v == 6 * i + 3) v = 6 * i;
  }
  if (torn)  // the triangle of the two centers and ring 1's vertex j = 4
    for (std::size_t k = 0; k < t.triangles.size(); ++k) {
      const Triangle& tri = t.triangles[k];
      auto has = [&](std::uint32_t v) { return tri[0] == v || tri[1] == v || tri[2] == v; };
      if (has(0) && has(6) && has(10)) {
        t.triangles.erase(t.triangles.begin() + static_cast<std::ptrdiff_t>(k));
        break;
      }
    }
  return t;
}

/// grid_torus(3, m): its hole is the triangle of the three inner vertices (j = m / 2, in the
/// plane z = 0), the first triangle of the result, apart from the torus's 6m.
inline std::pair<Mesh, Triangle> torus_with_a_triangular_hole(int m) {
  Mesh t = grid_torus(3, m);
  const std::uint32_t j = static_cast<std::uint32_t>(m / 2), step = static_cast<std::uint32_t>(m);
  return {t, Triangle{j, step + j, 2 * step + j}};
}

/// The unit square at height z, two triangles facing +z.
inline Mesh square(double z) {
  Mesh m;
  m.vertices = {{0, 0, z}, {1, 0, z}, {1, 1, z}, {0, 1, z}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

inline Mesh join(Mesh a, const Mesh& b) {
  const auto base = static_cast<std::uint32_t>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (Triangle t : b.triangles) a.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  return a;
}

/// The tetrahedron p0..p3 with its faces oriented outward, whatever the order of the corners.
inline Mesh tetrahedron(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3) {
  Mesh m;
  m.vertices = {p0, p1, p2, p3};
  for (std::uint32_t skip = 0; skip < 4; ++skip) {
    Triangle t{};
    int k = 0;
    for (std::uint32_t v = 0; v < 4; ++v)
      if (v != skip) t[k++] = v;
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]], &d = m.vertices[skip];
    const Vec3 u{b.x - a.x, b.y - a.y, b.z - a.z}, w{c.x - a.x, c.y - a.y, c.z - a.z};
    const Vec3 n{u.y * w.z - u.z * w.y, u.z * w.x - u.x * w.z, u.x * w.y - u.y * w.x};
    if (n.x * (d.x - a.x) + n.y * (d.y - a.y) + n.z * (d.z - a.z) > 0) std::swap(t[1], t[2]);
    m.triangles.push_back(t);
  }
  return m;
}

/// pinched_torus(false) with a small tetrahedron on the squeezed edge, outside the tube: the edge
/// has six triangles, four of them the pinched tube's, held by one fan at each end.
inline Mesh pinched_torus_and_tetrahedron() {
  const Vec3 p0 = {1, 0, 0}, p1 = {std::cos(M_PI / 4), std::sin(M_PI / 4), 0};
  const Vec3 out = {1.1 * std::cos(M_PI / 8), 1.1 * std::sin(M_PI / 8), 0};
  Mesh m = join(pinched_torus(false), tetrahedron(p0, p1, {out.x, out.y, 0.04}, {out.x, out.y, -0.04}));
  const std::uint32_t first = 48;  // the tetrahedron's p0 and p1 are the torus's vertices 0 and 6
  for (Triangle& t : m.triangles)
    for (std::uint32_t& v : t) v = v == first ? 0 : v == first + 1 ? 6 : v;
  return m;
}

/// Six triangles on one edge (11, 12), from a 1M scan of mech-holes-shark with 0.2% noise
/// (`--open`): the triangles around the edge's two ends, as the split received them. At vertex 12
/// one fan holds all six, at vertex 11 they fall into fans of four and two (a tangled edge,
/// split_non_manifold).
inline Mesh tangled_edge() {
  Mesh m;
  m.vertices = {
      {0.17219865685610336, 0.096799235868399433, -0.29565086145969394},
      {0.17718709674238592, 0.098197933367067863, -0.30136459733356341},
      {0.17809946761897219, 0.10021555606006928, -0.289694922236863},
      {0.175267527056952, 0.10025567084640333, -0.29289591644071045},
      {0.17797241796124091, 0.095445804862828734, -0.29952032691781616},
      {0.180196066072769, 0.096685896126177756, -0.29635014397687953},
      {0.17308432410476915, 0.095920117142776234, -0.29532508427159088},
      {0.17902122414943494, 0.10061969754764546, -0.29601351434607048},
      {0.17873041721812927, 0.091954191875358124, -0.29243602130531687},
      {0.17227865042719664, 0.094385795949500972, -0.29596783609841149},
      {0.17565355801274868, 0.10059458914975275, -0.29407938146489288},
      {0.17518241291591946, 0.095610229742437533, -0.29517623285192457},
      {0.17671627092070785, 0.097867114649390921, -0.29499195206764828}};
  m.triangles = {{6, 0, 12}, {11, 6, 12}, {12, 0, 11}, {11, 0, 1}, {12, 1, 4}, {12, 4, 11}, {1, 12, 11}, {9, 6, 11}, {11, 4, 9}, {12, 8, 11}, {5, 11, 8}, {5, 12, 11}, {8, 12, 2}, {12, 7, 10}, {12, 10, 3}, {12, 3, 2}, {12, 5, 7}};
  return m;
}

}  // namespace convect::core
