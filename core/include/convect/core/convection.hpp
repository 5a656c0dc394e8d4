#pragma once
// The SHRINK algorithm of paper 000 (sections 3.2 to 3.5) over a Delaunay triangulation, with the
// pseudo-surface held implicitly: a swept flag per cell and an open flag per facet.
//
// - Cells start unswept, except the infinite cells; the front starts as the convex hull facets
//   seen from their (infinite) swept side.
// - A half-facet is a facet seen from a swept cell toward its hidden cell. It is openable when the
//   hidden cell's fourth vertex lies strictly inside the facet's diametral sphere (the oriented
//   Gabriel test; never true toward an infinite cell), or, when pocket_ratio A > 0, when the
//   diametral radius exceeds A * the largest rho of the facet's vertices (section 3.5; the
//   smallest let a random gap beside a tight cluster open the surface of a large scan).
// - Opening a half-facet whose hidden cell is unswept sweeps that cell (its three other facets
//   join the front); if the hidden cell is already swept, the two coupled half-facets collapse.
// The swept set is the closure of the infinite cells under openable half-facets, so it does not
// depend on the order in which the front is processed.
//
// In the streaming regime (paper 001 section 3.2) the triangulation grows between calls to
// shrink(): only cells marked final (they can never be destroyed) are swept, an infinite cell
// joins the swept set when it becomes final, and a half-facet whose hidden cell is not final yet,
// or whose density test is not certain yet, waits in a pending list, unless its half-ball can
// no longer change and holds no sample: then it is rejected at once, whatever cell comes to lie
// behind it (the "decide early": openness is a property of the half-ball alone).
#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "convect/core/cell_set.hpp"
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
  Vertex_handle vertex(int k) const { return cell->vertex((index + 1 + k) & 3); }  // k in 0..2
  friend bool operator==(const HalfFacet& a, const HalfFacet& b) { return a.cell == b.cell && a.index == b.index; }
};

/// A half-facet in one word, for the lists that hold millions of them (the front, the rejected
/// ones): the cell's address with the index in its two low bits, which a cell's alignment leaves
/// free. Half the memory of a HalfFacet, which the 1M scans' lists faulted in fresh.
class PackedHalfFacet {
 public:
  PackedHalfFacet(const HalfFacet& h) : word_(reinterpret_cast<std::uintptr_t>(&*h.cell) | std::uintptr_t(h.index)) {}
  Cell_handle cell() const { return Cell_handle(reinterpret_cast<Delaunay::Cell*>(word_ & ~std::uintptr_t{3})); }
  HalfFacet unpack() const { return {cell(), static_cast<int>(word_ & 3)}; }

 private:
  static_assert(alignof(Delaunay::Cell) >= 4, "a cell's address must leave two bits free");
  std::uintptr_t word_;
};

/// The vertices of facet i of c in the order whose normal points away from c->vertex(i).
std::array<Vertex_handle, 3> outward_facet(Cell_handle c, int i);

/// Receives the operations of paper 000 section 3.4 as SHRINK performs them, and its rejections.
class ConvectionObserver {
 public:
  virtual ~ConvectionObserver() = default;
  /// Half-facet `h` is about to be replaced by the three hidden half-facets of `h.hidden()`.
  virtual void before_open(const HalfFacet& /*h*/) {}
  virtual void after_open(const HalfFacet& /*h*/) {}
  /// Half-facet `h` and its coupled half-facet are about to collapse.
  virtual void before_collapse(const HalfFacet& /*h*/) {}
  virtual void after_collapse(const HalfFacet& /*h*/) {}
  /// Half-facet `h` was tested, certainly not openable; its hidden cell is final, or (streaming)
  /// not yet, when the half-ball was settled.
  virtual void after_reject(const HalfFacet& /*h*/) {}
};

/// Where rho(v)^2 comes from.
class DensitySource {
 public:
  virtual ~DensitySource() = default;
  /// rho(v)^2, or nullopt while a later point may still change it.
  virtual std::optional<double> squared_rho(Vertex_handle v) = 0;
  /// rho(v)^2 over the points known now, final or not: later points only come closer, so it
  /// bounds the final value from above (infinite while fewer than k other points are known).
  virtual double squared_rho_now(Vertex_handle v) {
    return squared_rho(v).value_or(std::numeric_limits<double>::infinity());
  }
};

/// What the streaming engine knows of the points still to come (paper 001 section 3.2).
class LaterPoints {
 public:
  virtual ~LaterPoints() = default;
  /// True when no later point can fall inside or on the ball (center, squared radius).
  virtual bool cannot_enter(const Point& center, double squared_radius) const = 0;
};

/// One oriented output triangle: its normal (right-hand rule) points away from the unswept side,
/// or, for a thin facet, away from the side whose opposite vertex has the smaller input id.
struct RawTriangle {
  std::array<Vertex_handle, 3> vertices;
  bool thin;
  /// The unswept cell behind the triangle (none for a thin facet).
  Cell_handle inside;
};

/// Whether a sample vertex of `dt` (not scaffolding) lies strictly inside the diametral ball of
/// (a, b, c) and strictly on `side` of its plane, asked of every vertex: the half-ball search of
/// Convection (a scaffolding apex inside a sample facet's ball) for balls so large that a pass
/// over the vertices costs less than the search through the cells meeting them.
bool sample_in_half_ball_by_scan(const Delaunay& dt, const Point& a, const Point& b, const Point& c,
                                 CGAL::Orientation side);

/// Counts of what SHRINK did.
struct ConvectionCounts {
  std::uint64_t swept_cells = 0;   // finite cells swept
  std::uint64_t collapses = 0;     // coupled half-facet pairs collapsed
  std::uint64_t tests = 0;         // half-facets tested
  /// Tests that met a scaffolding point (streaming, bounded regime): the facet or its hidden
  /// cell has one, so the decision was forced rather than read off the samples' triangulation.
  std::uint64_t scaffold_tests = 0;
  /// Half-ball searches for a sample (a scaffolding apex inside a sample facet's ball) whose
  /// ball was so large that every vertex was asked instead of the cells meeting it.
  std::uint64_t half_ball_scans = 0;
};

/// Runs SHRINK on a triangulation whose cell states it owns.
class Convection {
 public:
  enum class Regime {
    /// The triangulation is complete: every cell is final, every infinite cell swept.
    in_core,
    /// The triangulation grows; the caller marks cells final (finalize()) as they become so.
    streaming,
  };

  /// `density` provides rho when pocket_ratio > 0; when null, an exact kd-tree over the current
  /// vertices is built (in-core use). `later` (streaming) lets half-facets be rejected before
  /// their hidden cell is final. The triangulation must have dimension 3.
  Convection(Delaunay& dt, ConvectionParams params, Regime regime = Regime::in_core,
             DensitySource* density = nullptr, const LaterPoints* later = nullptr);

  /// Marks `c` final (streaming): an infinite cell is swept and its hull facet joins the front.
  void finalize(Cell_handle c);
  /// Gives the pending half-facets another chance at the next shrink() (streaming).
  void retry_pending();
  std::size_t pending() const { return pending_.size(); }
  const std::vector<HalfFacet>& pending_half_facets() const { return pending_; }
  /// Replaces each pending half-facet h by f(h) (streaming, when the caller rebuilds the
  /// triangulation and moves the cell states over).
  template <class F>
  void remap_pending(F f) {
    for (HalfFacet& h : pending_) h = f(h);
  }
  /// Drops the pending half-facets h for which gone(h) (streaming: seen from cells about to be
  /// destroyed).
  template <class F>
  void erase_pending_if(F gone) {
    pending_.erase(std::remove_if(pending_.begin(), pending_.end(), gone), pending_.end());
  }

  /// Runs SHRINK from the current front to its fixpoint. `progress` hears of swept cells out of
  /// all finite cells (an upper bound: most runs end below 100% of it).
  void shrink(ConvectionObserver* observer = nullptr, const ProgressCallback& progress = {});

  /// The raw result (in-core regime), triangle by triangle to `visit`: every facet between a
  /// swept and an unswept cell, plus every facet between two swept cells openable from neither
  /// side (a thin part), each once.
  void raw_surface(const std::function<void(const RawTriangle&)>& visit) const;

  bool swept(Cell_handle c) const { return (c->info().bits & kSwept) != 0; }
  bool final(Cell_handle c) const { return (c->info().bits & kFinal) != 0; }
  bool open(Cell_handle c, int i) const { return (c->info().bits & (1u << i)) != 0; }
  bool rejected(Cell_handle c, int i) const { return (c->info().bits & (1u << (4 + i))) != 0; }

  enum class Openness { no, yes, unknown };
  /// Which rho the density rule reads: only final ones (else the answer is unknown), or each as
  /// it stands now (DensitySource::squared_rho_now; the streaming engine's forced rule).
  enum class Rho { final, now };
  /// The opening condition for half-facet `h` (see the file comment); unknown only when the
  /// density rule needs a rho that is not final yet. Scaffolding points are not samples: a facet
  /// through one is empty space and always opens, and when only the hidden apex is one, the
  /// half-ball is searched for samples (sample_in_half_ball).
  Openness openable(const HalfFacet& h, Rho rho = Rho::final);

  const ConvectionCounts& counts() const { return counts_; }
  const Delaunay& triangulation() const { return dt_; }
  const ConvectionParams& params() const { return params_; }

  static constexpr std::uint16_t kSwept = 1u << 8;
  static constexpr std::uint16_t kFinal = 1u << 9;
  /// Set by the streaming engine on a final unswept cell that will never be swept: no half-facet
  /// opens toward it. In the exact regime none would anyway; the bounded regime seals some cells
  /// by its horizon, and this keeps the emitted triangles around them valid.
  static constexpr std::uint16_t kSealed = 1u << 10;
  /// Set on the cells of a bubble (bubbles.hpp), sealed too: the default surface drops their
  /// facets.
  static constexpr std::uint16_t kBubble = 1u << 14;

 private:
  /// True when a sample vertex lies strictly inside the diametral ball of h's facet, on the side
  /// of its hidden cell: the oriented Gabriel test of paper 000 (Definition 3) read off the samples
  /// alone, for a hidden apex that is a scaffolding point inside that ball.
  bool sample_in_half_ball(const HalfFacet& h);
  /// sample_in_half_ball()'s answer `found`, once its search's memory is given back when large.
  bool end_half_ball_search(bool found);
  /// The density rule alone for the facet (a, b, c): no when it is off.
  Openness density_openness(Vertex_handle a, Vertex_handle b, Vertex_handle c, Rho rho);
  void mark_open(const HalfFacet& h);
  void reject(const HalfFacet& h, ConvectionObserver* observer);
  /// True when no later point can enter the diametral ball of h's facet (streaming).
  bool half_ball_settled(const HalfFacet& h) const;
  void sweep(Cell_handle c, int entered_through);

  Delaunay& dt_;
  ConvectionParams params_;
  Regime regime_;
  double squared_ratio_;
  std::unique_ptr<DensitySource> own_density_;  // the kd-tree source, when none was given
  DensitySource* density_;
  const LaterPoints* later_;
  std::vector<PackedHalfFacet> front_;
  std::vector<HalfFacet> pending_;         // waiting for a final hidden cell or a final rho
  std::vector<PackedHalfFacet> rejected_;  // in-core: half-facets tested and found not openable
  std::vector<Cell_handle> ball_queue_;  // sample_in_half_ball's search, kept between calls
  CellSet ball_seen_;
  ConvectionCounts counts_;
};

}  // namespace convect::core
