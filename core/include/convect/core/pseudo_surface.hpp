#pragma once
// Read-only view of the pseudo-surface of paper 000 section 3.4 as a Convection holds it
// implicitly. Its half-facets are the facets of swept cells that are not open, seen toward their
// hidden cell; two half-facets are adjacent across an edge when turning around that edge through
// swept cells and open facets leads from one to the other. A pseudo-vertex is a fan of corners
// linked across edges, so several pseudo-vertices can share one point (section 3.4).
// Used by tests and diagnostics; SHRINK itself never needs the adjacency.
#include <vector>

#include "convect/core/convection.hpp"

namespace convect::core {

/// How two coupled half-facets are attached before they collapse (the eight cases of 3.4.1-3.4.8).
struct CollapseKind {
  int common_vertices;
  int common_edges;
  friend bool operator<(const CollapseKind& a, const CollapseKind& b) {
    return a.common_vertices != b.common_vertices ? a.common_vertices < b.common_vertices
                                                  : a.common_edges < b.common_edges;
  }
};

class PseudoSurface {
 public:
  explicit PseudoSurface(const Convection& convection) : convection_(convection) {}

  /// True when `h` is a half-facet of the current pseudo-surface.
  bool contains(const HalfFacet& h) const;

  /// The half-facet adjacent to `h` across its edge (a, b).
  HalfFacet neighbor(const HalfFacet& h, Vertex_handle a, Vertex_handle b) const;

  /// The half-facet coupled with `h` (same facet, seen from the other side).
  static HalfFacet coupled(const HalfFacet& h);

  /// For coupled half-facets `h` and coupled(h), both on the surface: the number of pseudo-vertices
  /// and pseudo-edges they share.
  CollapseKind classify_collapse(const HalfFacet& h) const;

  /// All half-facets of the pseudo-surface.
  std::vector<HalfFacet> half_facets() const;

  /// V - E + F of the pseudo-surface, V counting pseudo-vertices (fans). Throws std::logic_error
  /// if the adjacency is not symmetric (a broken pseudo-surface).
  long euler_characteristic() const;

 private:
  bool is_wall(Cell_handle c, int i) const;
  const Convection& convection_;
};

}  // namespace convect::core
