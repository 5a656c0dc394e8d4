#pragma once
// Removing many vertices at once (paper 001 section 3.2: the scaffolding above the loaded region
// goes before the next slice): the vertices go with their cells (the hole), and the hole is
// filled with the Delaunay cells of the vertices that stay. Every other cell keeps its handle and
// its state. CGAL removes one vertex at a time, each time triangulating its neighbours; the
// scaffolding points' stars are large and overlap, so one refill of their union costs less.
//
// Why the fillers come from the hole's own vertices: a cell of the Delaunay triangulation of the
// kept vertices that lies in the hole has an empty circumsphere, so it is a cell of the
// triangulation of the hole's kept vertices alone; those cells tile the hole, bounded by the
// facets between a hole cell and a kept one. The fillers are the cells of that small
// triangulation reached from the inner side of those facets without crossing one.
#include <cstdint>
#include <vector>

#include "convect/core/delaunay.hpp"

namespace convect::streaming {

class HoleRefill {
 public:
  /// Plans the removal of the vertices in `going`, those with the flag `flag`
  /// (VertexInfo::flags); the hole's cells get `mark`, a scratch bit of their state, until
  /// apply() or the plan's end. Uses the vertices' archive numbers as scratch.
  HoleRefill(core::Delaunay& dt, const std::vector<core::Vertex_handle>& going, std::uint8_t flag,
             std::uint16_t mark);
  ~HoleRefill();
  HoleRefill(const HoleRefill&) = delete;
  HoleRefill& operator=(const HoleRefill&) = delete;

  /// False when the hole cannot be refilled this way: it reaches the infinite vertex, its kept
  /// vertices do not span three dimensions or number 2^21 or more (the facet keys hold three
  /// numbers below that), or their triangulation does not match the hole's
  /// boundary (not expected: CGAL's symbolic perturbation makes the triangulation of a point set
  /// unique, cospherical or not, so the small one agrees with the whole; checked all the same).
  /// Nothing may be applied then: the caller removes the vertices one by one instead.
  bool possible() const { return possible_; }

  /// Replaces the hole's cells by the fillers, in the state a cell gets on construction, and
  /// removes the vertices. Only when possible(); once. Returns the fillers.
  std::vector<core::Cell_handle> apply();

 private:
  /// A facet between a hole cell and a kept cell: the local filler on the hole's side and the
  /// facet's index in it, `kept` and the facet's index in that.
  struct Boundary {
    core::Cell_handle filler;
    int filler_index;
    core::Cell_handle kept;
    int kept_index;
  };
  bool plan();

  core::Delaunay& dt_;
  const std::vector<core::Vertex_handle>& going_;
  std::uint8_t flag_;
  std::uint16_t mark_;
  std::vector<core::Cell_handle> hole_;
  std::vector<core::Vertex_handle> around_;  // the hole's kept vertices, by their number in local_
  core::Delaunay local_;                     // their triangulation (vertex id = number in around_)
  std::vector<core::Cell_handle> fillers_;   // cells of local_ inside the hole
  std::vector<Boundary> boundary_;
  bool possible_ = false;
  bool applied_ = false;
};

}  // namespace convect::streaming
