#pragma once
// The SHRINK algorithm of paper 000 (sections 3.2 to 3.5) over a Delaunay triangulation, with the
// pseudo-surface held implicitly: a swept flag per cell and an open flag per facet.
//
// - Cells start unswept, except the infinite cells; the front starts as the convex hull facets
//   seen from their (infinite) swept side.
// - A half-facet is a facet seen from a swept cell toward its hidden cell. It is openable when the
//   hidden cell's fourth vertex lies strictly inside the facet's diametral sphere (the oriented
//   Gabriel test; never true toward an infinite cell), or, when pocket_ratio A > 0, when the
//   diametral radius exceeds A * min rho over the facet's vertices (section 3.5).
// - Opening a half-facet whose hidden cell is unswept sweeps that cell (its three other facets
//   join the front); if the hidden cell is already swept, the two coupled half-facets collapse.
// The swept set is the closure of the infinite cells under openable half-facets, so it does not
// depend on the order in which the front is processed.
#include <cstdint>
#include <memory>
#include <vector>

#include "convect/core/delaunay.hpp"
#include "convect/core/local_density.hpp"
#include "convect/core/progress.hpp"

namespace convect::core {

/// Parameters of the opening condition.
struct ConvectionParams {
  /// A in the density rule; 0 disables it (plain oriented Gabriel test).
  double pocket_ratio = 0;
  /// k in rho(v) = distance to the k-th nearest other distinct point.
  int pocket_k = 4;
};

/// A facet of the triangulation named by one of its cells and the index of the opposite vertex.
/// As a half-facet it is seen from `cell` toward `cell->neighbor(index)`.
struct HalfFacet {
  Cell_handle cell;
  int index;
  Cell_handle hidden() const { return cell->neighbor(index); }
  friend bool operator==(const HalfFacet& a, const HalfFacet& b) { return a.cell == b.cell && a.index == b.index; }
};

/// Receives the operations of paper 000 section 3.4 as SHRINK performs them (for tests and
/// diagnostics; the engine runs without one).
class ConvectionObserver {
 public:
  virtual ~ConvectionObserver() = default;
  /// Half-facet `h` is about to be replaced by the three hidden half-facets of `h.hidden()`.
  virtual void before_open(const HalfFacet& /*h*/) {}
  virtual void after_open(const HalfFacet& /*h*/) {}
  /// Half-facet `h` and its coupled half-facet are about to collapse.
  virtual void before_collapse(const HalfFacet& /*h*/) {}
  virtual void after_collapse(const HalfFacet& /*h*/) {}
};

/// One oriented output triangle: its normal (right-hand rule) points away from the unswept side,
/// or, for a thin facet, away from the side whose opposite vertex has the smaller input id.
struct RawTriangle {
  std::array<Vertex_handle, 3> vertices;
  bool thin;
};

/// Counts of what SHRINK did.
struct ConvectionCounts {
  std::uint64_t swept_cells = 0;   // finite cells swept
  std::uint64_t collapses = 0;     // coupled half-facet pairs collapsed
  std::uint64_t tests = 0;         // half-facets tested
};

/// Runs SHRINK on a triangulation whose cell states it owns. The triangulation must have
/// dimension 3 and must not change while this object is in use.
class Convection {
 public:
  Convection(Delaunay& dt, ConvectionParams params);

  /// Runs SHRINK from the current front to its fixpoint. `progress` hears of swept cells out of
  /// all finite cells (an upper bound: most runs end below 100% of it).
  void shrink(ConvectionObserver* observer = nullptr, const ProgressCallback& progress = {});

  /// The raw result: every facet between a swept and an unswept cell, plus every facet between
  /// two swept cells openable from neither side (a thin part), each written once.
  std::vector<RawTriangle> raw_surface() const;

  bool swept(Cell_handle c) const { return (c->info() & kSwept) != 0; }
  bool open(Cell_handle c, int i) const { return (c->info() & (1u << i)) != 0; }
  /// The opening condition for half-facet `h` (see the file comment).
  bool openable(const HalfFacet& h);
  /// rho(v)^2 of section 3.5, cached on the vertex.
  double squared_rho(Vertex_handle v);

  const ConvectionCounts& counts() const { return counts_; }
  const Delaunay& triangulation() const { return dt_; }

 private:
  static constexpr CellState kSwept = 1u << 4;
  void mark_open(const HalfFacet& h);
  void sweep(Cell_handle c, int entered_through);

  Delaunay& dt_;
  ConvectionParams params_;
  double squared_ratio_;
  std::unique_ptr<KNearest> nearest_;  // built when the density rule is on
  std::vector<HalfFacet> front_;
  std::vector<HalfFacet> rejected_;  // half-facets tested and found not openable
  ConvectionCounts counts_;
};

}  // namespace convect::core
