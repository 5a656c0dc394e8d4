#pragma once
// Eviction's rebuild (paper 001 section 3.2, memory follows the active band): the triangulation
// is rebuilt on the vertices that stay, in place, each cell of the new triangulation made of the
// same vertices as a cell of the old one with that cell's state. The old cells wait in a compact
// archive while the old triangulation is destroyed, so that the two triangulations are never held
// at once; when copied, the refill's plan and the new cells take the old cells' slots
// (cell_room.hpp) instead of new memory.
//
// Two ways, the same result (the Delaunay triangulation of the kept vertices, unique under CGAL's
// symbolic perturbation, cospherical points or not):
// - copied: where the going vertices' stars can be refilled (hole_refill.hpp: the hole does not
//   reach the hull), the archive holds every cell that stays with its neighbours, and the
//   fillers; the new triangulation is made of them directly, with no geometric test;
// - triangulated again: elsewhere the kept vertices are inserted afresh and each new cell finds
//   its old state by its vertices.
// Either way the new cells are laid out in the spatial order of their vertices (CGAL's Hilbert
// sort), which later steps' memory accesses follow (the vertices too when triangulated again).
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "convect/core/delaunay.hpp"
#include "convect/streaming/stream_types.hpp"
#include "cell_room.hpp"
#include "hole_refill.hpp"
#include "packed_cells.hpp"

namespace convect::streaming {

class CellArchive {
 public:
  /// More going vertices on the hull than this, and the rebuild triangulates again.
  static constexpr std::size_t kHullRemovals = 64;

  /// True when the vertices without `flag` span three dimensions (a rebuild keeps the dimension).
  static bool spans_three_dimensions(const core::Delaunay& dt, std::uint8_t flag);

  /// Archives `dt` without the vertices `going`, those with the flag `flag` (VertexInfo::flags),
  /// which must leave the others spanning three dimensions: numbers the kept vertices and keeps
  /// the state of every cell made of them alone. A new cell no old cell had the vertices of gets
  /// `filler`. `mark` is a scratch bit of the cells' state (HoleRefill's). Writes the vertices'
  /// archive numbers and the cells' scratch numbers. A few going vertices on the hull (at most
  /// kHullRemovals) leave `dt` at once, by CGAL's removal, so that the others' hole can be
  /// refilled: no cell of a going vertex may be used after.
  /// The refill's plan waits for rebuild(), once the old cells are freed, so that its own
  /// triangulation does not add to them. `heap`, when given, gets the heap in use at each stage
  /// (archived here, the rest in rebuild()).
  CellArchive(core::Delaunay& dt, const std::vector<core::Vertex_handle>& going, std::uint8_t flag,
              std::uint16_t mark, std::uint16_t filler, StreamStats::RebuildHeap* heap = nullptr);

  /// True when the rebuild copies the cells that stay (the hole can be refilled as far as its
  /// collection tells), false when it triangulates the kept vertices again; after rebuild(), how
  /// it did (false too if the refill's plan failed after all).
  bool copies() const { return copies_; }

  /// Before rebuild(): a ticket for a cell `c` made of kept vertices (its entry), to find its
  /// successor with after rebuild(); the same cell named twice gets the same ticket.
  std::uint32_t name(core::Cell_handle c);
  /// The number of a kept vertex, in either triangulation.
  std::uint32_t number(core::Vertex_handle v) const { return v->info().archive_number; }

  /// Clears `dt` and makes the triangulation of the kept vertices in it, each vertex with its
  /// data and each cell with its state: the old cell's with the same vertices, facet bits moved
  /// with their opposite vertices, or the filler's. Reads the heap's cleared, planned and rebuilt
  /// stages.
  void rebuild(core::Delaunay& dt);

  /// After rebuild(): the successor of a named cell.
  core::Cell_handle named(std::uint32_t ticket) const;
  /// The vertex with number `n` (after rebuild(): its successor).
  core::Vertex_handle vertex(std::uint32_t n) const { return vertex_[n]; }

 private:
  /// A cell triangulated again, by the numbers of its vertices in ascending order (its facet bits
  /// in key order: bit m and 4 + m for the facet opposite key[m]). A copied cell keeps its own
  /// order (copied_).
  using Key = std::array<std::uint32_t, 4>;
  struct Entry {
    Key key;
    std::uint16_t bits;
  };
  /// The archive number of a vertex not kept.
  static constexpr std::uint32_t kNotKept = ~std::uint32_t{0};

  /// Removes the going vertices on the hull if they are few, their new cells given the filler's
  /// state; returns the other going vertices, or all of them.
  std::vector<core::Vertex_handle> remove_from_hull(core::Delaunay& dt, const std::vector<core::Vertex_handle>& going,
                                                    std::uint8_t flag) const;
  /// Numbers the vertices without `flag` in spatial order (vertex_), the others kNotKept.
  void number_kept(const core::Delaunay& dt, std::uint8_t flag);
  /// Archives the cells that stay with their neighbours, and where each of the hole's boundary
  /// facets lies in them.
  void archive_copy(const core::Delaunay& dt);
  /// Frees the old cells, their room kept for the new ones (cell_room.hpp), and the going
  /// vertices.
  void free_old(core::Delaunay& dt);
  /// The cells that stay, made again in that room from the archive, which then goes: the
  /// refill's plan comes after, in its place.
  void copy_kept(core::Delaunay& dt);
  /// The refill's plan, made in the rest of the room, and its fillers, made and linked to the
  /// kept cells; false if it failed (then the kept cells are archived by key, as when
  /// triangulated again).
  bool add_fillers(core::Delaunay& dt);
  /// The kept cells made so far by key (entries_), their tickets in ticket_of_entry_.
  void rekey_copied();
  /// Archives the cells made of kept vertices, not in the filler's state, by key.
  void archive_by_key(const core::Delaunay& dt);
  void triangulate_into(core::Delaunay& dt);
  /// True when every vertex of `c` is kept.
  bool stays(core::Cell_handle c) const;
  /// The entry with key `k`, or entries_.size().
  std::size_t find(const Key& k) const;
  /// The key of `c` and, for each vertex index i of `c`, the position of its number in the key.
  Key sorted(core::Cell_handle c, std::array<int, 4>& position) const;
  /// The same for the vertex numbers of a cell in its own order.
  static Key sorted(const Key& numbers, std::array<int, 4>& position);

  /// Reads the heap into `field` of heap_, if given.
  void read_heap(std::uint64_t StreamStats::RebuildHeap::*field) const;

  std::uint16_t filler_;
  StreamStats::RebuildHeap* heap_;
  std::vector<core::Vertex_handle> vertex_;                      // by number, the infinite vertex last
  bool copies_ = false;
  std::vector<core::Vertex_handle> inside_;                      // the going vertices the refill removes
  std::optional<HoleRefill> refill_;                             // when copied, until rebuild()
  std::vector<std::pair<std::uint32_t, int>> boundary_kept_;     // by face: the kept cell's entry, the facet's index
  PackedCells copied_;                                           // when copied, until copy_kept(): by ticket, with neighbours
  std::vector<Entry> entries_;                                   // when triangulated again: sorted by key
  std::vector<std::uint32_t> ticket_of_entry_;                   // when rekeyed: each entry's ticket (copied_ number)
  std::vector<core::Cell_handle> named_;                         // when triangulated again: by ticket
  MadeCells made_;                                               // when copied: the new cells, by ticket, then the fillers
};

}  // namespace convect::streaming
