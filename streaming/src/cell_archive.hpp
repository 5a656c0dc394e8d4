#pragma once
// Eviction's rebuild (paper 001 section 3.2, memory follows the active band): the triangulation
// is rebuilt on the vertices that stay, in place, and each cell of the new triangulation made of
// the same vertices as a cell of the old one takes that cell's state back. The old states wait in
// a compact archive while the old triangulation is freed, so that the two triangulations are
// never held at once.
#include <array>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "convect/core/delaunay.hpp"

namespace convect::streaming {

class CellArchive {
 public:
  /// A cell by the numbers of its vertices, ascending (the infinite vertex is numbered last).
  using Key = std::array<std::uint32_t, 4>;

  /// Numbers the vertices of `dt` for which keep(v) and archives the state of every cell made of
  /// them alone, unless it is `filler`, the state of a new cell no old cell had the vertices of.
  /// Only the vertices' archive numbers (core::VertexInfo) are written in `dt`.
  CellArchive(const core::Delaunay& dt, const std::function<bool(core::Vertex_handle)>& keep, std::uint16_t filler);

  /// Before rebuild(): a ticket for archived cell `c` (made of kept vertices, not in the filler's
  /// state), to find its successor with after rebuild(); the same cell named twice gets the same
  /// ticket.
  std::uint32_t name(core::Cell_handle c);
  /// The number of a kept vertex, in either triangulation.
  std::uint32_t number(core::Vertex_handle v) const { return v->info().archive_number; }

  /// True when the kept vertices span three dimensions (a rebuild keeps the dimension).
  bool spans_three_dimensions() const;

  /// Clears `dt` and triangulates the kept vertices into it, each with its data.
  void rebuild(core::Delaunay& dt);

  /// After rebuild(), once for every cell `c` of the new triangulation: the bits the old cell
  /// with the vertices of `c` had, its facet bits moved with their opposite vertices (the
  /// filler's when no old cell had those vertices); `c` answers that old cell's ticket.
  std::uint16_t adopt(core::Cell_handle c);
  /// After every cell was adopted: the successor of a named cell.
  core::Cell_handle named(std::uint32_t ticket) const { return named_[ticket]; }
  /// After rebuild(): the vertex with number `n`.
  core::Vertex_handle vertex(std::uint32_t n) const { return vertex_[n]; }

 private:
  struct Entry {
    Key key;
    std::uint16_t bits;  // facet bits in key order: bit m (and 4 + m) for the facet opposite key[m]
    std::uint32_t ticket;
  };
  static constexpr std::uint32_t kNoTicket = ~std::uint32_t{0};
  std::vector<Entry>::iterator find(const Key& k);
  /// The key of `c` and, for each vertex index i of `c`, the position of its number in the key.
  Key sorted(core::Cell_handle c, std::array<int, 4>& position) const;

  /// The archive number of a vertex not kept.
  static constexpr std::uint32_t kNotKept = ~std::uint32_t{0};
  std::uint16_t filler_;
  std::vector<std::pair<core::Point, core::VertexInfo>> kept_;  // by number, the infinite vertex excluded
  std::vector<core::Vertex_handle> vertex_;                     // after rebuild(): by number
  std::vector<Entry> entries_;                                  // sorted by key
  std::vector<core::Cell_handle> named_;                        // by ticket
};

}  // namespace convect::streaming
