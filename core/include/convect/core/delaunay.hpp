#pragma once
// The 3D Delaunay triangulation the engine works in: CGAL's Delaunay_triangulation_3 over the
// Exact_predicates_inexact_constructions_kernel (exact predicates, double constructions), with
// per-vertex and per-cell data the convection needs.
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/tags.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

namespace convect::core {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;

/// Per-vertex data: the input index of the point (first occurrence when duplicated) and the square
/// of the local density rho(v) of paper 000 section 3.5, computed lazily (NaN until known).
struct VertexInfo {
  std::uint32_t id = std::numeric_limits<std::uint32_t>::max();
  /// Left to the streaming engine (listed as active, announced in a patch, retired).
  std::uint8_t flags = 0;
  /// A scaffolding point of the streaming engine's bounded regime (paper 001 section 3.2), not a
  /// sample: no output uses it, and the convection sees through it (see Convection::openable).
  bool scaffold = false;
  /// Streaming: the slice that brought the point (1 for the first), for the emission lag; for a
  /// refinement point, the slice whose refinement inserted it.
  std::uint32_t slice = 0;
  /// Streaming: the slice at which rho(v) was last found not final (it cannot become final
  /// before the next slice).
  std::uint32_t rho_pending_at = 0;
  /// Streaming: the vertex's number in the eviction rebuild's archive (cell_archive.hpp); scratch
  /// numbering elsewhere (hole_refill.hpp, the engine's peak count).
  std::uint32_t archive_number = 0;
  /// Streaming: rho(v)^2 over the points loaded at rho_pending_at (StreamingDensity::squared_rho_now).
  float squared_rho_now = std::numeric_limits<float>::infinity();
  double squared_rho = std::numeric_limits<double>::quiet_NaN();
};

/// Per-cell convection state (paper 000 section 3.2), see Convection:
/// bits 0-3: facet i is open (crossed to sweep a cell, or its coupled half-facets collapsed);
/// bits 4-7: the half-facet of facet i seen from this (swept) cell was tested and rejected;
/// bit 8: swept; bit 9: final (no later point can conflict with the cell);
/// bit 10: sealed (streaming): final, unswept and never to be swept, see Convection::kSealed;
/// in-core, in_bubble() marks with it the cells of regions too large to be bubbles;
/// bits 11, 13 and 15: left to the streaming engine (scratch marks, refinement refused);
/// bit 14: in a bubble, an unswept region the default surface drops (Convection::kBubble);
/// bit 12 (kFreshCell): set on construction, cleared by Convection's constructor and by the
/// streaming engine when it first sees the cell, so that the cells made by an operation can be
/// told apart from the ones it kept. CGAL constructs a new state for every cell it creates.
constexpr std::uint16_t kFreshCell = 1u << 12;
struct CellState {
  std::uint16_t bits = kFreshCell;

  /// A number for the length of one operation that lists cells (the streaming engine's eviction
  /// rebuild, cell_archive.hpp, and hole refill, hole_refill.hpp). Kept as bytes so that the
  /// state needs no more than 2-byte alignment and fits in the padding of CGAL's cell.
  std::uint32_t scratch() const {
    std::uint32_t n;
    std::memcpy(&n, scratch_.data(), sizeof n);
    return n;
  }
  void set_scratch(std::uint32_t n) { std::memcpy(scratch_.data(), &n, sizeof n); }

 private:
  std::array<std::uint8_t, 4> scratch_{};
};

/// CGAL's vertex base with a creation stamp (its Has_timestamp, as Mesh_3 uses): CGAL then orders
/// vertex handles by creation instead of by address, in its own maps of handles too (a vertex
/// removal's), so that the cells it makes, and the streaming engine's decisions that follow
/// their order, do not depend on where the heap put the vertices. 8 bytes a vertex.
template <class Vb>
class Stamped_vertex_base : public Vb {
 public:
  using Vb::Vb;
  template <class Tds2>
  struct Rebind_TDS {
    using Other = Stamped_vertex_base<typename Vb::template Rebind_TDS<Tds2>::Other>;
  };
  using Has_timestamp = CGAL::Tag_true;
  std::size_t time_stamp() const { return stamp_; }
  void set_time_stamp(const std::size_t& stamp) { stamp_ = stamp; }

 private:
  std::size_t stamp_ = std::size_t(-1);
};

using Vertex_base = Stamped_vertex_base<CGAL::Triangulation_vertex_base_with_info_3<VertexInfo, Kernel>>;
using Cell_base = CGAL::Triangulation_cell_base_with_info_3<CellState, Kernel,
                                                            CGAL::Delaunay_triangulation_cell_base_3<Kernel>>;
using Tds = CGAL::Triangulation_data_structure_3<Vertex_base, Cell_base, CGAL::Sequential_tag>;
using Delaunay = CGAL::Delaunay_triangulation_3<Kernel, Tds>;

// CellState sits in the padding after CGAL's own cell data (4 handles each way and a byte).
static_assert(sizeof(Tds::Cell) <= 72, "CellState no longer fits in the padding of CGAL's cell");

using Cell_handle = Delaunay::Cell_handle;
using Vertex_handle = Delaunay::Vertex_handle;

}  // namespace convect::core
