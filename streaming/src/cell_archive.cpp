#include "cell_archive.hpp"

#include <CGAL/Spatial_sort_traits_adapter_3.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "convect/core/affine_span.hpp"
#include "convect/core/release.hpp"
#include "cell_room.hpp"
#include "heap_memory.hpp"

namespace convect::streaming {

using core::Cell_handle;
using core::Vertex_handle;

namespace {

/// Facet bits (0-3 open, 4-7 rejected, see core/delaunay.hpp) re-indexed: those of facet i go to
/// facet where[i]; the other bits stay.
std::uint16_t reindex(std::uint16_t bits, const std::array<int, 4>& where) {
  std::uint16_t out = bits & ~std::uint16_t(0xff);
  for (int i = 0; i < 4; ++i) {
    if (bits & (1u << i)) out |= std::uint16_t(1u << where[i]);
    if (bits & (1u << (4 + i))) out |= std::uint16_t(1u << (4 + where[i]));
  }
  return out;
}

}  // namespace

Cell_handle CellArchive::named(std::uint32_t ticket) const {
  return copies_ ? made_.at(ticket) : named_[ticket];
}

void CellArchive::read_heap(std::uint64_t StreamStats::RebuildHeap::*field) const {
  if (heap_) heap_->*field = heap_in_use();
}

CellArchive::CellArchive(core::Delaunay& dt, const std::vector<Vertex_handle>& going, std::uint8_t flag,
                         std::uint16_t mark, std::uint16_t filler, StreamStats::RebuildHeap* heap)
    : filler_(filler), heap_(heap) {
  // The refill's collection numbers vertices too: it goes first. What the caller freed goes back
  // before the archive takes its room.
  inside_ = remove_from_hull(dt, going, flag);
  refill_.emplace(dt, inside_, flag, mark, HoleRefill::Deferred{});
  return_free_memory();
  number_kept(dt, flag);
  copies_ = refill_->collected();
  if (copies_) {
    archive_copy(dt);
    refill_->forget_hole();
  } else {
    refill_.reset();
    archive_by_key(dt);
  }
  read_heap(&StreamStats::RebuildHeap::archived);
}

void CellArchive::number_kept(const core::Delaunay& dt, std::uint8_t flag) {
  std::vector<core::Point> points;
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    if (v->info().flags & flag) {
      v->info().archive_number = kNotKept;
      continue;
    }
    vertex_.push_back(v);
    points.push_back(v->point());
  }
  std::vector<std::size_t> order(vertex_.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  auto by_index = CGAL::make_property_map(points);
  CGAL::spatial_sort(order.begin(), order.end(), CGAL::Spatial_sort_traits_adapter_3<core::Kernel, decltype(by_index)>(by_index));
  std::vector<Vertex_handle> by_number;
  by_number.reserve(vertex_.size() + 1);
  for (std::size_t k : order) {
    vertex_[k]->info().archive_number = static_cast<std::uint32_t>(by_number.size());
    by_number.push_back(vertex_[k]);
  }
  dt.infinite_vertex()->info().archive_number = static_cast<std::uint32_t>(by_number.size());
  by_number.push_back(dt.infinite_vertex());
  vertex_ = std::move(by_number);
}

void CellArchive::archive_copy(const core::Delaunay& dt) {
  // The cells that stay are those of kept vertices alone (outside the hole), archived in the
  // order of their lowest vertex number, which is spatial (a counting sort; ties in the old
  // order): the order the new cells are made in (copy_kept). Each takes its position in the
  // archive as its scratch number, so that its neighbours find it; counted first, so that the
  // packed archive is allocated once.
  constexpr std::uint32_t kGoes = ~std::uint32_t{0};
  auto lowest = [&](Cell_handle c) {
    return std::min(std::min(number(c->vertex(0)), number(c->vertex(1))), std::min(number(c->vertex(2)), number(c->vertex(3))));
  };
  std::vector<std::uint32_t> start(vertex_.size() + 1, 0);
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c)
    if (stays(c)) ++start[lowest(c) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  const std::uint32_t kept = start.back();
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) c->info().set_scratch(stays(c) ? start[lowest(c)]++ : kGoes);
  core::release(start);
  copied_ = PackedCells(kept, static_cast<std::uint32_t>(vertex_.size()));
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    const std::uint32_t at = c->info().scratch();
    if (at == kGoes) continue;
    copied_.set_bits(at, c->info().bits);
    for (int i = 0; i < 4; ++i) {
      copied_.set_vertex(at, i, number(c->vertex(i)));
      const std::uint32_t across = c->neighbor(i)->info().scratch();
      if (across != kGoes) copied_.set_neighbour(at, i, across);  // a hole's: add_fillers()
    }
  }
  boundary_kept_.reserve(refill_->faces().size());
  for (const HoleRefill::Face& f : refill_->faces()) boundary_kept_.emplace_back(f.kept->info().scratch(), f.kept_index);
}

void CellArchive::free_old(core::Delaunay& dt) {
  auto& tds = dt.tds();
  empty_keeping_room(tds.cells());  // the plan's cells and the new ones take its slots again
  for (auto v = tds.vertices().begin(); v != tds.vertices().end();) {
    const Vertex_handle going = v++;
    if (going->info().archive_number == kNotKept) tds.delete_vertex(going);
  }
  read_heap(&StreamStats::RebuildHeap::cleared);
}

void CellArchive::copy_kept(core::Delaunay& dt) {
  // In the archive's order, out of the old cells' room: made_ holds them in runs, by archive
  // position (a cell's ticket). A facet toward the hole is linked to cell 0 until add_fillers().
  auto& tds = dt.tds();
  made_ = {};
  for (std::uint32_t e = 0; e < copied_.size(); ++e) {
    Cell_handle c = tds.create_cell(vertex_[copied_.vertex(e, 0)], vertex_[copied_.vertex(e, 1)],
                                    vertex_[copied_.vertex(e, 2)], vertex_[copied_.vertex(e, 3)]);
    c->info().bits = copied_.bits(e);
    made_.add(c);
  }
  made_.index();
  for (std::uint32_t e = 0; e < copied_.size(); ++e) {
    Cell_handle c = made_.at(e);
    for (int i = 0; i < 4; ++i) {
      c->set_neighbor(i, made_.at(copied_.neighbour(e, i)));
      c->vertex(i)->set_cell(c);
    }
  }
  copied_ = {};
}

bool CellArchive::add_fillers(core::Delaunay& dt) {
  const OccupiedRoom room{dt.tds().cells(), made_};
  const bool planned = refill_->plan(&room);
  if (heap_) heap_->planned = refill_->heap_at_plan();
  const std::vector<std::pair<std::uint32_t, int>> boundary_kept = std::move(boundary_kept_);
  if (!planned) {
    refill_.reset();
    rekey_copied();
    return false;
  }
  // The fillers after the kept cells, in the room the plan gave back.
  auto& tds = dt.tds();
  const std::vector<HoleRefill::Filler>& fillers = refill_->fillers();
  const std::uint32_t first = made_.size();
  for (const HoleRefill::Filler& f : fillers) {
    Cell_handle c = tds.create_cell(f.vertex[0], f.vertex[1], f.vertex[2], f.vertex[3]);
    c->info().bits = filler_;
    made_.add(c);
  }
  made_.index();
  for (std::uint32_t k = 0; k < fillers.size(); ++k) {
    Cell_handle c = made_.at(first + k);
    for (int i = 0; i < 4; ++i) {
      if (fillers[k].neighbour[i] != HoleRefill::kBoundary) c->set_neighbor(i, made_.at(first + fillers[k].neighbour[i]));
      c->vertex(i)->set_cell(c);  // a kept vertex inside the hole has no other cell
    }
  }
  const std::vector<HoleRefill::Boundary>& boundary = refill_->boundary();
  for (std::size_t k = 0; k < boundary.size(); ++k) {
    const auto [kept, kept_index] = boundary_kept[k];
    Cell_handle a = made_.at(kept), b = made_.at(first + boundary[k].filler);
    a->set_neighbor(kept_index, b);
    b->set_neighbor(boundary[k].filler_index, a);
  }
  refill_.reset();
  return true;
}

void CellArchive::rekey_copied() {
  // The refill's plan failed once the old cells were gone (not expected, hole_refill.hpp): the
  // kept vertices are triangulated again, and each new cell finds its old state by key, from the
  // kept cells made so far (by ticket).
  std::vector<Entry> by_ticket(made_.size());
  for (std::uint32_t e = 0; e < made_.size(); ++e) {
    std::array<int, 4> position;
    by_ticket[e].key = sorted(made_.at(e), position);
    by_ticket[e].bits = reindex(made_.at(e)->info().bits, position);
  }
  made_ = {};
  ticket_of_entry_.resize(by_ticket.size());
  std::iota(ticket_of_entry_.begin(), ticket_of_entry_.end(), std::uint32_t{0});
  std::sort(ticket_of_entry_.begin(), ticket_of_entry_.end(),
            [&](std::uint32_t a, std::uint32_t b) { return by_ticket[a].key < by_ticket[b].key; });
  entries_.reserve(by_ticket.size());
  for (std::uint32_t t : ticket_of_entry_) entries_.push_back(by_ticket[t]);
}

void CellArchive::archive_by_key(const core::Delaunay& dt) {
  // Two passes, so that the archive is allocated once at its size.
  auto archived = [&](Cell_handle c) { return c->info().bits != filler_ && stays(c); };
  std::size_t count = 0;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) count += archived(c);
  entries_.reserve(count);
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    if (!archived(c)) continue;
    std::array<int, 4> position;
    const Key key = sorted(c, position);
    entries_.push_back({key, reindex(c->info().bits, position)});
  }
  std::sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) { return a.key < b.key; });
}

CellArchive::Key CellArchive::sorted(Cell_handle c, std::array<int, 4>& position) const {
  return sorted(Key{number(c->vertex(0)), number(c->vertex(1)), number(c->vertex(2)), number(c->vertex(3))}, position);
}

CellArchive::Key CellArchive::sorted(const Key& numbers, std::array<int, 4>& position) {
  std::array<std::pair<std::uint32_t, int>, 4> by_number;
  for (int i = 0; i < 4; ++i) by_number[i] = {numbers[i], i};
  std::sort(by_number.begin(), by_number.end());
  Key k;
  for (int m = 0; m < 4; ++m) {
    k[m] = by_number[m].first;
    position[by_number[m].second] = m;
  }
  return k;
}

std::size_t CellArchive::find(const Key& k) const {
  auto e = std::lower_bound(entries_.begin(), entries_.end(), k, [](const Entry& a, const Key& b) { return a.key < b; });
  return static_cast<std::size_t>((e != entries_.end() && e->key == k ? e : entries_.end()) - entries_.begin());
}

bool CellArchive::stays(Cell_handle c) const {
  for (int i = 0; i < 4; ++i)
    if (number(c->vertex(i)) == kNotKept) return false;
  return true;
}

std::uint32_t CellArchive::name(Cell_handle c) {
  if (!stays(c)) throw std::logic_error("CellArchive::name: the cell does not stay");
  if (copies()) return c->info().scratch();
  std::array<int, 4> position;
  const std::size_t e = find(sorted(c, position));
  if (e == entries_.size()) throw std::logic_error("CellArchive::name: the cell was not archived");
  return static_cast<std::uint32_t>(e);
}

bool CellArchive::spans_three_dimensions(const core::Delaunay& dt, std::uint8_t flag) {
  core::AffineSpan span;
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
    if (!(v->info().flags & flag) && span.add(v->point())) return true;
  return false;
}

std::vector<Vertex_handle> CellArchive::remove_from_hull(core::Delaunay& dt, const std::vector<Vertex_handle>& going,
                                                         std::uint8_t flag) const {
  // In the bounded regime the hull is the box's corners and the few scaffolding points on its
  // faces; elsewhere a removal may bring going vertices behind to the hull, removed in turn up to
  // kHullRemovals in all (the refill is then refused, and the rebuild triangulates again). A
  // removal's new cells are the only ones in the fresh state (the engine has seen every other):
  // made of kept vertices, or of going ones that the refill replaces.
  std::vector<Vertex_handle> removed, hull, around;
  std::vector<Cell_handle> cells;
  for (;;) {
    hull.clear();
    dt.incident_vertices(dt.infinite_vertex(), std::back_inserter(hull));
    hull.erase(std::remove_if(hull.begin(), hull.end(), [&](Vertex_handle v) { return !(v->info().flags & flag); }),
               hull.end());
    if (hull.empty() || removed.size() + hull.size() > kHullRemovals) break;
    for (Vertex_handle v : hull) {
      around.clear();
      dt.incident_vertices(v, std::back_inserter(around));
      dt.remove(v);
      removed.push_back(v);  // its handle only compared from now on
      for (Vertex_handle u : around) {
        if (dt.is_infinite(u)) continue;
        cells.clear();
        dt.incident_cells(u, std::back_inserter(cells));
        for (Cell_handle c : cells)
          if (c->info().bits == core::kFreshCell) c->info().bits = filler_;
      }
    }
  }
  if (removed.empty()) return going;
  std::sort(removed.begin(), removed.end());
  std::vector<Vertex_handle> inside;
  inside.reserve(going.size() - removed.size());
  for (Vertex_handle v : going)
    if (!std::binary_search(removed.begin(), removed.end(), v)) inside.push_back(v);
  return inside;
}

void CellArchive::rebuild(core::Delaunay& dt) {
  if (copies_) {
    free_old(dt);
    copy_kept(dt);
    copies_ = add_fillers(dt);
  }
  if (!copies_) triangulate_into(dt);
  read_heap(&StreamStats::RebuildHeap::rebuilt);
  core::release(entries_);
  copied_ = {};
}

void CellArchive::triangulate_into(core::Delaunay& dt) {
  std::vector<std::pair<core::Point, core::VertexInfo>> kept;  // by number, the infinite vertex excluded
  kept.reserve(vertex_.size() - 1);
  for (std::size_t n = 0; n + 1 < vertex_.size(); ++n) kept.emplace_back(vertex_[n]->point(), vertex_[n]->info());
  dt.clear();
  read_heap(&StreamStats::RebuildHeap::cleared);
  Cell_handle hint;
  for (std::size_t n = 0; n < kept.size(); ++n) {  // numbered in spatial order
    Vertex_handle v = dt.insert(kept[n].first, hint);
    v->info() = kept[n].second;
    vertex_[n] = v;
    hint = v->cell();
  }
  vertex_.back() = dt.infinite_vertex();
  dt.infinite_vertex()->info().archive_number = static_cast<std::uint32_t>(kept.size());
  named_.resize(entries_.size());
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    std::array<int, 4> position;
    const std::size_t e = find(sorted(c, position));
    if (e == entries_.size()) {
      c->info().bits = filler_;
      continue;
    }
    named_[e] = c;
    std::array<int, 4> index;  // of the vertex at each key position
    for (int i = 0; i < 4; ++i) index[position[i]] = i;
    c->info().bits = reindex(entries_[e].bits, index);
  }
  if (ticket_of_entry_.empty()) return;
  std::vector<Cell_handle> by_ticket(named_.size());
  for (std::size_t e = 0; e < named_.size(); ++e) by_ticket[ticket_of_entry_[e]] = named_[e];
  named_ = std::move(by_ticket);
  core::release(ticket_of_entry_);
}

}  // namespace convect::streaming
