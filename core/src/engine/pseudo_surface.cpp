#include "convect/core/pseudo_surface.hpp"

#include <map>
#include <numeric>
#include <stdexcept>

namespace convect::core {
namespace {

/// The vertex of facet i of c that is neither a nor b.
Vertex_handle third_vertex(Cell_handle c, int i, Vertex_handle a, Vertex_handle b) {
  for (int k = 1; k < 4; ++k) {
    Vertex_handle v = c->vertex((i + k) & 3);
    if (v != a && v != b) return v;
  }
  throw std::logic_error("edge is not on the facet");
}

std::array<Vertex_handle, 3> facet_vertices(const HalfFacet& h) {
  return {h.cell->vertex((h.index + 1) & 3), h.cell->vertex((h.index + 2) & 3), h.cell->vertex((h.index + 3) & 3)};
}

}  // namespace

bool PseudoSurface::is_wall(Cell_handle c, int i) const {
  const Delaunay& dt = convection_.triangulation();
  for (int k = 1; k < 4; ++k)
    if (dt.is_infinite(c->vertex((i + k) & 3))) return false;  // the outside is one open region
  return !convection_.open(c, i);
}

bool PseudoSurface::contains(const HalfFacet& h) const { return convection_.swept(h.cell) && is_wall(h.cell, h.index); }

HalfFacet PseudoSurface::coupled(const HalfFacet& h) {
  Cell_handle n = h.hidden();
  return {n, n->index(h.cell)};
}

HalfFacet PseudoSurface::neighbor(const HalfFacet& h, Vertex_handle a, Vertex_handle b) const {
  // Turn around edge ab, starting inside h.cell and leaving it through its other facet on ab.
  Cell_handle cur = h.cell;
  int facet = cur->index(third_vertex(cur, h.index, a, b));
  for (std::size_t steps = 0; steps < 100000; ++steps) {
    if (is_wall(cur, facet)) return {cur, facet};
    Vertex_handle u = third_vertex(cur, facet, a, b);
    // The next cell's other facet on ab is the one opposite u, the third vertex of the shared facet.
    cur = cur->neighbor(facet);
    facet = cur->index(u);
  }
  throw std::logic_error("rotation around an edge did not end");
}

CollapseKind PseudoSurface::classify_collapse(const HalfFacet& h) const {
  const HalfFacet g = coupled(h);
  const auto vs = facet_vertices(h);
  CollapseKind kind{0, 0};
  for (int e = 0; e < 3; ++e)
    if (neighbor(h, vs[e], vs[(e + 1) % 3]) == g) ++kind.common_edges;
  for (Vertex_handle v : vs) {
    // Walk the fan of the corner (h, v) and look for g on it.
    HalfFacet cur = h;
    Vertex_handle across = (v == vs[0]) ? vs[1] : vs[0];
    for (std::size_t steps = 0; steps < 100000; ++steps) {
      HalfFacet next = neighbor(cur, v, across);
      Vertex_handle other = third_vertex(next.cell, next.index, v, across);
      if (next == g) {
        ++kind.common_vertices;
        break;
      }
      if (next == h) break;
      cur = next;
      across = other;
    }
  }
  return kind;
}

std::vector<HalfFacet> PseudoSurface::half_facets() const {
  std::vector<HalfFacet> out;
  const Delaunay& dt = convection_.triangulation();
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c)
    for (int i = 0; i < 4; ++i)
      if (contains({c, i})) out.push_back({c, i});
  return out;
}

long PseudoSurface::euler_characteristic() const {
  const std::vector<HalfFacet> faces = half_facets();
  std::map<std::pair<const void*, int>, std::size_t> id;
  for (std::size_t f = 0; f < faces.size(); ++f) id[{&*faces[f].cell, faces[f].index}] = f;
  auto corner_slot = [](const HalfFacet& h, Vertex_handle v) {
    for (int k = 1; k < 4; ++k)
      if (h.cell->vertex((h.index + k) & 3) == v) return k - 1;
    throw std::logic_error("vertex is not on the half-facet");
  };
  std::vector<std::size_t> parent(3 * faces.size());
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto vs = facet_vertices(faces[f]);
    for (int e = 0; e < 3; ++e) {
      Vertex_handle a = vs[e], b = vs[(e + 1) % 3];
      HalfFacet g = neighbor(faces[f], a, b);
      if (!(neighbor(g, a, b) == faces[f])) throw std::logic_error("pseudo-surface adjacency is not symmetric");
      const std::size_t gid = id.at({&*g.cell, g.index});
      parent[find(3 * f + corner_slot(faces[f], a))] = find(3 * gid + corner_slot(g, a));
      parent[find(3 * f + corner_slot(faces[f], b))] = find(3 * gid + corner_slot(g, b));
    }
  }
  long vertices = 0;
  for (std::size_t x = 0; x < parent.size(); ++x) vertices += find(x) == x;
  const long faces_count = static_cast<long>(faces.size());
  const long edges = 3 * faces_count / 2;
  return vertices - edges + faces_count;
}

}  // namespace convect::core
