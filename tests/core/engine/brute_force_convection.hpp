#pragma once
// A brute-force implementation of the --raw definition (issue "Foundation", paper 000 section
// 3.2), written independently of the engine: swept set by fixpoint iteration over all cells,
// the Gabriel test by exact constructions, rho by an all-pairs nearest-neighbour scan, and
// orientation by the orientation predicate.
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <array>
#include <functional>
#include <map>
#include <set>
#include <vector>

#include "convect/core/geometry_types.hpp"

namespace convect::test {

/// An oriented triangle by coordinates, rotated so that its smallest vertex comes first.
using CoordTriangle = std::array<std::array<double, 3>, 3>;

inline CoordTriangle canonical(CoordTriangle t) {
  const int m = static_cast<int>(std::min_element(t.begin(), t.end()) - t.begin());
  std::rotate(t.begin(), t.begin() + m, t.end());
  return t;
}

struct RawResult {
  std::multiset<CoordTriangle> surface;  // swept/unswept facets
  std::multiset<CoordTriangle> thin;     // swept/swept facets openable from neither side
  /// The surface facets whose unswept cell lies in a region (unswept cells connected through
  /// facets) of at most `bubble_cells` cells: what the default surface drops.
  std::multiset<CoordTriangle> bubble;
};

inline RawResult brute_force_raw(const std::vector<core::Vec3>& input, double pocket_ratio, int k,
                                 std::size_t bubble_cells = 0) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using EK = CGAL::Exact_predicates_exact_constructions_kernel;
  using Vb = CGAL::Triangulation_vertex_base_with_info_3<std::size_t, K>;
  using Tds = CGAL::Triangulation_data_structure_3<Vb>;
  using Dt = CGAL::Delaunay_triangulation_3<K, Tds>;
  using Cell = Dt::Cell_handle;
  using Vertex = Dt::Vertex_handle;

  // Distinct points, each with the index of its first occurrence.
  std::map<std::array<double, 3>, std::size_t> first;
  for (std::size_t i = 0; i < input.size(); ++i) first.emplace(std::array<double, 3>{input[i].x, input[i].y, input[i].z}, i);
  std::vector<std::pair<K::Point_3, std::size_t>> pts;
  for (const auto& [c, i] : first) pts.push_back({K::Point_3(c[0], c[1], c[2]), i});
  Dt dt(pts.begin(), pts.end());

  // rho(v)^2 by scanning all pairs.
  std::map<Vertex, double> rho2;
  if (pocket_ratio > 0) {
    std::vector<Vertex> vs;
    for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) vs.push_back(v);
    for (Vertex v : vs) {
      std::vector<double> d;
      for (Vertex w : vs)
        if (w != v) d.push_back(CGAL::squared_distance(v->point(), w->point()));
      std::sort(d.begin(), d.end());
      rho2[v] = d[std::min<std::size_t>(k, d.size()) - 1];
    }
  }
  auto to_exact = [](const K::Point_3& p) { return EK::Point_3(p.x(), p.y(), p.z()); };
  auto facet_points = [](Cell c, int i) {
    return std::array<Vertex, 3>{c->vertex((i + 1) % 4), c->vertex((i + 2) % 4), c->vertex((i + 3) % 4)};
  };
  auto openable = [&](Cell from, int i) {
    const auto f = facet_points(from, i);
    Cell hidden = from->neighbor(i);
    if (!dt.is_infinite(hidden)) {
      const Vertex d = hidden->vertex(hidden->index(from));
      const EK::Point_3 center = CGAL::circumcenter(to_exact(f[0]->point()), to_exact(f[1]->point()), to_exact(f[2]->point()));
      if (CGAL::squared_distance(center, to_exact(d->point())) < CGAL::squared_distance(center, to_exact(f[0]->point())))
        return true;
    }
    if (pocket_ratio <= 0) return false;
    const double r2 = CGAL::to_double(CGAL::squared_radius(to_exact(f[0]->point()), to_exact(f[1]->point()), to_exact(f[2]->point())));
    const double m = std::max({rho2[f[0]], rho2[f[1]], rho2[f[2]]});
    return r2 > pocket_ratio * pocket_ratio * m;
  };

  std::set<Cell> swept;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c)
    if (dt.is_infinite(Cell(c))) swept.insert(c);
  for (bool changed = true; changed;) {
    changed = false;
    for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
      if (!swept.count(c)) continue;
      for (int i = 0; i < 4; ++i) {
        Cell n = c->neighbor(i);
        if (!swept.count(n) && openable(c, i)) changed = swept.insert(n).second || changed;
      }
    }
  }

  // Unswept regions by union-find over all facets between unswept cells, then their sizes.
  std::map<Cell, Cell> parent;
  std::function<Cell(Cell)> root = [&](Cell c) {
    Cell& p = parent.try_emplace(c, c).first->second;
    if (p != c) p = root(p);
    return p;
  };
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
    if (swept.count(c)) continue;
    for (int i = 0; i < 4; ++i)
      if (!swept.count(c->neighbor(i))) parent[root(c)] = root(c->neighbor(i));
  }
  std::map<Cell, std::size_t> region_size;
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c)
    if (!swept.count(c)) ++region_size[root(c)];
  auto coords = [](Vertex v) { return std::array<double, 3>{v->point().x(), v->point().y(), v->point().z()}; };
  auto oriented_away_from = [&](Cell c, int i) {
    auto f = facet_points(c, i);
    if (CGAL::orientation(f[0]->point(), f[1]->point(), f[2]->point(), c->vertex(i)->point()) == CGAL::POSITIVE)
      std::swap(f[1], f[2]);
    return canonical({coords(f[0]), coords(f[1]), coords(f[2])});
  };
  auto id = [&](Vertex v) { return dt.is_infinite(v) ? std::size_t(-1) : v->info(); };
  RawResult result;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    for (int i = 0; i < 4; ++i) {
      const auto f = facet_points(c, i);
      if (dt.is_infinite(f[0]) || dt.is_infinite(f[1]) || dt.is_infinite(f[2])) continue;
      Cell n = c->neighbor(i);
      const int j = n->index(Cell(c));
      const bool cs = swept.count(c), ns = swept.count(n);
      if (!cs && ns) {
        // c is unswept (so finite): orient away from its opposite vertex, on the unswept side.
        result.surface.insert(oriented_away_from(c, i));
        if (region_size[root(c)] <= bubble_cells) result.bubble.insert(oriented_away_from(c, i));
      } else if (cs && ns && Cell(c) < n && !openable(c, i) && !openable(n, j)) {
        const bool from_c = id(c->vertex(i)) < id(n->vertex(j));
        result.thin.insert(from_c ? oriented_away_from(c, i) : oriented_away_from(n, j));
      }
    }
  }
  return result;
}

}  // namespace convect::test
