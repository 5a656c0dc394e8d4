#pragma once
// The eviction rebuild's new cells in the memory of the old ones (cell_archive.hpp). CGAL's cell
// container frees its blocks only when cleared, and the next cells then come from new blocks,
// each page faulted in afresh (about 11 us a page on the VM measured: half of a 1M stream's page
// faults came from there and the trims around it); emptied cell by cell it keeps them, and hands
// the slots out again in memory order.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <iterator>
#include <vector>

#include "convect/core/delaunay.hpp"

namespace convect::streaming {

using CellRoom = core::Tds::Cell_range;

/// Destroys every cell of `cells` and keeps their blocks: last first, so that CGAL's free list
/// (last in, first out) gives the slots back first to last, in the order the new cells are made.
inline void empty_keeping_room(CellRoom& cells) {
  for (auto c = cells.end(); !cells.empty();) cells.erase(--c);
}

/// Cells made one after another, by rank (the order they were made), held as runs of consecutive
/// slots: the cells made in a room come out in memory order, so a million take a few hundred runs
/// instead of a handle each (8 bytes a cell where an eviction's rebuild peaks). Any order works;
/// only the size differs.
class MadeCells {
 public:
  /// The cell made next (rank size()).
  void add(core::Cell_handle c) {
    core::Tds::Cell* p = &*c;
    // Compared as addresses: the slot after a run's last may lie past its block.
    const auto next = [&] {
      return reinterpret_cast<std::uintptr_t>(runs_.back().first) + (size_ - runs_.back().rank) * sizeof(core::Tds::Cell);
    };
    if (runs_.empty() || reinterpret_cast<std::uintptr_t>(p) != next()) runs_.push_back({size_, p});
    ++size_;
  }
  /// After the last add(), before at() and holds().
  void index() {
    first_run_.assign((std::size_t{size_} >> kShift) + 1, 0);
    std::uint32_t k = 0;
    for (std::size_t b = 0; b < first_run_.size(); ++b) {
      while (k + 1 < runs_.size() && runs_[k + 1].rank <= (b << kShift)) ++k;
      first_run_[b] = k;
    }
    by_address_.clear();
    for (std::size_t r = 0; r < runs_.size(); ++r) {
      const std::uint32_t end = r + 1 < runs_.size() ? runs_[r + 1].rank : size_;
      by_address_.push_back({runs_[r].first, end - runs_[r].rank});
    }
    std::sort(by_address_.begin(), by_address_.end(), [](const Span& a, const Span& b) { return a.first < b.first; });
  }
  std::uint32_t size() const { return size_; }
  std::size_t runs() const { return runs_.size(); }
  /// The cell of rank `rank` (below size()).
  core::Cell_handle at(std::uint32_t rank) const {
    std::uint32_t k = first_run_[rank >> kShift];
    while (k + 1 < runs_.size() && runs_[k + 1].rank <= rank) ++k;
    return CellRoom::s_iterator_to(*(runs_[k].first + (rank - runs_[k].rank)));
  }
  /// True when `c` is one of the cells made (by its slot).
  bool holds(const core::Tds::Cell* c) const {
    auto after = std::upper_bound(by_address_.begin(), by_address_.end(), c,
                                  [](const core::Tds::Cell* p, const Span& s) { return std::less<>()(p, s.first); });
    if (after == by_address_.begin()) return false;
    const Span& s = *std::prev(after);
    return std::less<>()(c, s.first + s.count);
  }

 private:
  static constexpr unsigned kShift = 10;  // ranks per entry of first_run_: 2^kShift
  struct Run {
    std::uint32_t rank;  // of its first cell
    core::Tds::Cell* first;
  };
  struct Span {
    core::Tds::Cell* first;
    std::uint32_t count;
  };
  std::vector<Run> runs_;
  std::vector<std::uint32_t> first_run_;  // by rank >> kShift: the run holding the first such rank
  std::vector<Span> by_address_;          // the runs by the address of their first cell
  std::uint32_t size_ = 0;
};

/// A cell container and the cells made in it, whose free slots can be lent (CellRoomLoan).
struct OccupiedRoom {
  CellRoom& cells;
  const MadeCells& made;
};

/// Lends the blocks of `room` to triangulation `t` while the loan lasts, and takes them back with
/// t's own, every cell of t destroyed: a scratch triangulation made between the old cells and the
/// new (HoleRefill's plan, after the kept cells are made again: cell_archive.hpp) makes its cells
/// in the room's free slots. The room's cells, `foreign`, stay as they are but are in t's
/// container meanwhile: only t's own may be listed from it (own()). t must be in
/// three dimensions (CGAL's lower dimensions walk the whole container), and not be used after the
/// loan but to destroy it.
class CellRoomLoan {
 public:
  CellRoomLoan(CellRoom& room, core::Delaunay& t, const MadeCells& foreign) : room_(room), t_(t), foreign_(foreign) {
    t_.tds().cells().merge(room_);  // t's own first cells stay where they are
  }
  ~CellRoomLoan() {
    CellRoom& cells = t_.tds().cells();
    std::size_t left = cells.size() - foreign_.size();  // t's own
    for (auto c = cells.end(); left > 0;) {  // last first, as empty_keeping_room()
      if (own(--c)) {
        cells.erase(c);
        --left;
      }
    }
    room_.merge(cells);
  }
  CellRoomLoan(const CellRoomLoan&) = delete;
  CellRoomLoan& operator=(const CellRoomLoan&) = delete;

  /// True when cell `c` of t's container is t's, not the room's.
  bool own(core::Cell_handle c) const { return !foreign_.holds(&*c); }

 private:
  CellRoom& room_;
  core::Delaunay& t_;
  const MadeCells& foreign_;
};

}  // namespace convect::streaming
