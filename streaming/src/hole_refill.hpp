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
#include <array>
#include <cstdint>
#include <vector>

#include "cell_room.hpp"
#include "convect/core/delaunay.hpp"

namespace convect::streaming {

class HoleRefill {
 public:
  /// Plans the removal of the vertices in `going`, those with the flag `flag`
  /// (VertexInfo::flags); the hole's cells get `mark`, a scratch bit of their state, until
  /// apply() or the plan's end. Uses the vertices' archive numbers as scratch.
  HoleRefill(core::Delaunay& dt, const std::vector<core::Vertex_handle>& going, std::uint8_t flag,
             std::uint16_t mark);
  /// Collects the hole only (its kept vertices and its boundary); plan() follows, after
  /// forget_hole() if the hole's cells are to go first: the plan then reads only the kept
  /// vertices (cell_archive.hpp plans after the old cells are freed).
  struct Deferred {};
  HoleRefill(core::Delaunay& dt, const std::vector<core::Vertex_handle>& going, std::uint8_t flag,
             std::uint16_t mark, Deferred);
  ~HoleRefill();
  HoleRefill(const HoleRefill&) = delete;
  HoleRefill& operator=(const HoleRefill&) = delete;

  /// False when the collection already tells that the hole cannot be refilled: it reaches the
  /// infinite vertex.
  bool collected() const { return collected_; }
  /// Unmarks the hole's cells and forgets them, before they go.
  void forget_hole();
  /// Triangulates the kept vertices and finds the fillers (once, after a deferred collection);
  /// returns possible(). The triangulation's cells take the free slots of `room` when given
  /// (cell_room.hpp), which gets them back free.
  bool plan(const OccupiedRoom* room = nullptr);

  /// False when the hole cannot be refilled this way: not collected(), or its kept vertices do
  /// not span three dimensions, or their triangulation does not match the hole's boundary (not
  /// expected: CGAL's symbolic perturbation makes the triangulation of a point set unique,
  /// cospherical or not, so the small one agrees with the whole; checked all the same).
  /// Nothing may be applied then: the caller removes the vertices one by one instead.
  bool possible() const { return possible_; }

  /// Replaces the hole's cells by the fillers, in the state a cell gets on construction, and
  /// removes the vertices. Only when possible() and not deferred; once. Returns the fillers.
  std::vector<core::Cell_handle> apply();

  /// A facet of the hole's boundary, between a hole cell and a kept one, as collected: its kept
  /// vertices by their positions among the hole's, ordered so that the hole lies on their
  /// positive side, and the kept cell with the facet's index in it.
  struct Face {
    std::array<std::uint32_t, 3> around;
    core::Cell_handle kept;
    int kept_index;
  };
  const std::vector<Face>& faces() const { return faces_; }

  /// A cell that fills the hole, for a caller that builds the new triangulation itself
  /// (cell_archive.hpp) instead of apply(): its vertices, kept ones of `dt`, and across each
  /// facet the filler there, by its position in fillers(), or kBoundary.
  struct Filler {
    std::array<core::Vertex_handle, 4> vertex;
    std::array<std::uint32_t, 4> neighbour;
  };
  static constexpr std::uint32_t kBoundary = ~std::uint32_t{0};
  /// A facet between a filler and a cell of `dt` that stays: the filler's position and the
  /// facet's index in it. boundary()[k] is the facet faces()[k], which names the kept cell.
  struct Boundary {
    std::uint32_t filler;
    int filler_index;
  };
  /// Only when possible().
  const std::vector<Filler>& fillers() const { return fillers_; }
  const std::vector<Boundary>& boundary() const { return boundary_; }
  /// The heap in use (heap_in_use()) while the plan was at its largest: its local triangulation
  /// and the boundary's facet table.
  std::uint64_t heap_at_plan() const { return heap_at_plan_; }

 private:
  bool collect();

  core::Delaunay& dt_;
  const std::vector<core::Vertex_handle>& going_;
  std::uint8_t flag_;
  std::uint16_t mark_;
  std::vector<core::Cell_handle> hole_;
  std::vector<core::Vertex_handle> around_;  // the hole's kept vertices, by their position
  std::vector<Face> faces_;
  std::vector<Filler> fillers_;
  std::vector<Boundary> boundary_;
  std::uint64_t heap_at_plan_ = 0;
  bool collected_ = false;
  bool possible_ = false;
  bool applied_ = false;
};

}  // namespace convect::streaming
