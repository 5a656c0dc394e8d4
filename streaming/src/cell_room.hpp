#pragma once
// The eviction rebuild's new cells in the memory of the old ones (cell_archive.hpp). CGAL's cell
// container frees its blocks only when cleared, and the next cells then come from new blocks,
// each page faulted in afresh (about 11 us a page on the VM measured, a quarter of a 1M stream's
// faults); emptied cell by cell it keeps them, and hands the slots out again in memory order.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "convect/core/delaunay.hpp"

namespace convect::streaming {

using CellRoom = core::Tds::Cell_range;

/// Destroys every cell of `cells` and keeps their blocks: last first, so that CGAL's free list
/// (last in, first out) gives the slots back first to last, in the order the new cells are made.
inline void empty_keeping_room(CellRoom& cells) {
  for (auto c = cells.end(); !cells.empty();) cells.erase(--c);
}

/// Lends the blocks of `room` (a container whose cells are all destroyed) to triangulation `t`
/// while the loan lasts, and takes them back with t's own, every cell of t destroyed: a scratch
/// triangulation made while the old cells are gone and before the new ones (HoleRefill's plan)
/// makes its cells there too. t must not be used after the loan but to destroy it.
class CellRoomLoan {
 public:
  CellRoomLoan(CellRoom* room, core::Delaunay& t) : room_(room), t_(t) {
    if (room_) t_.tds().cells().merge(*room_);  // t's own first cells (its infinite vertex's) stay
  }
  ~CellRoomLoan() {
    if (!room_) return;
    empty_keeping_room(t_.tds().cells());
    room_->merge(t_.tds().cells());
  }
  CellRoomLoan(const CellRoomLoan&) = delete;
  CellRoomLoan& operator=(const CellRoomLoan&) = delete;

 private:
  CellRoom* room_;
  core::Delaunay& t_;
};

/// Cells made one after another, by rank (the order they were made), held as runs of consecutive
/// slots: the cells made in a room come out in memory order, so a million take a few hundred runs
/// instead of a handle each (8 bytes a cell where an eviction's rebuild peaks). Any order works;
/// only the size differs.
class MadeCells {
 public:
  /// The cell made next (rank size()).
  void add(core::Cell_handle c) {
    core::Tds::Cell* p = &*c;
    if (runs_.empty() || p != runs_.back().first + (size_ - runs_.back().rank)) runs_.push_back({size_, p});
    ++size_;
  }
  /// After the last add(), before at().
  void index() {
    first_run_.assign((std::size_t{size_} >> kShift) + 1, 0);
    std::uint32_t k = 0;
    for (std::size_t b = 0; b < first_run_.size(); ++b) {
      while (k + 1 < runs_.size() && runs_[k + 1].rank <= (b << kShift)) ++k;
      first_run_[b] = k;
    }
  }
  std::uint32_t size() const { return size_; }
  std::size_t runs() const { return runs_.size(); }
  /// The cell of rank `rank` (below size()).
  core::Cell_handle at(std::uint32_t rank) const {
    std::uint32_t k = first_run_[rank >> kShift];
    while (k + 1 < runs_.size() && runs_[k + 1].rank <= rank) ++k;
    return CellRoom::s_iterator_to(*(runs_[k].first + (rank - runs_[k].rank)));
  }

 private:
  static constexpr unsigned kShift = 10;  // ranks per entry of first_run_: 2^kShift
  struct Run {
    std::uint32_t rank;  // of its first cell
    core::Tds::Cell* first;
  };
  std::vector<Run> runs_;
  std::vector<std::uint32_t> first_run_;  // by rank >> kShift: the run holding the first such rank
  std::uint32_t size_ = 0;
};

}  // namespace convect::streaming
