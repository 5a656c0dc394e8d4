#include "hole_refill.hpp"

#include "heap_memory.hpp"

#include <CGAL/Spatial_sort_traits_adapter_3.h>
#include <CGAL/spatial_sort.h>
#include <boost/property_map/function_property_map.hpp>

#include <algorithm>
#include <array>
#include <numeric>
#include <optional>
#include <utility>

#include "convect/core/release.hpp"

namespace convect::streaming {

using core::Cell_handle;
using core::Vertex_handle;

namespace {

// Bits of the local triangulation's cell states (fresh on construction: core::kFreshCell).
constexpr std::uint16_t kBoundaryFacets = 0x000f;  // bit i: facet i lies on the hole's boundary
constexpr std::uint16_t kFiller = 1u << 8;        // inside the hole
static_assert((core::kFreshCell & (kBoundaryFacets | kFiller)) == 0);

}  // namespace

HoleRefill::HoleRefill(core::Delaunay& dt, const std::vector<Vertex_handle>& going, std::uint8_t flag,
                       std::uint16_t mark, Deferred)
    : dt_(dt), going_(going), flag_(flag), mark_(mark) {
  collected_ = collect();
}

HoleRefill::HoleRefill(core::Delaunay& dt, const std::vector<Vertex_handle>& going, std::uint8_t flag,
                       std::uint16_t mark)
    : HoleRefill(dt, going, flag, mark, Deferred{}) {
  plan();
}

HoleRefill::~HoleRefill() {
  if (applied_) return;
  for (Cell_handle c : hole_) c->info().bits &= ~mark_;
}

void HoleRefill::forget_hole() {
  for (Cell_handle c : hole_) c->info().bits &= ~mark_;
  core::release(hole_);
  for (Face& f : faces_) f.kept = Cell_handle();
}

bool HoleRefill::collect() {
  // The hole is the union of the going vertices' stars: flood it from their cells, number its
  // kept vertices and list its boundary.
  auto going = [&](Vertex_handle v) { return (v->info().flags & flag_) != 0; };
  auto take = [&](Cell_handle c) {
    c->info().bits |= mark_;
    hole_.push_back(c);
  };
  for (Vertex_handle v : going_)
    if (!(v->cell()->info().bits & mark_)) take(v->cell());
  for (std::size_t next = 0; next < hole_.size(); ++next) {
    Cell_handle c = hole_[next];
    if (dt_.is_infinite(c)) return false;
    for (int i = 0; i < 4; ++i) {
      Vertex_handle v = c->vertex(i);
      std::uint32_t& number = v->info().archive_number;
      if (!going(v) && !(number < around_.size() && around_[number] == v)) {
        number = static_cast<std::uint32_t>(around_.size());
        around_.push_back(v);
      }
    }
    for (int i = 0; i < 4; ++i) {
      Cell_handle n = c->neighbor(i);
      if (n->info().bits & mark_) continue;
      if (going(n->vertex(0)) || going(n->vertex(1)) || going(n->vertex(2)) || going(n->vertex(3))) {
        take(n);
        continue;
      }
      // A kept cell, maybe infinite: the facet's vertices with the hole on their positive side.
      Face f{{c->vertex((i + 1) & 3)->info().archive_number, c->vertex((i + 2) & 3)->info().archive_number,
              c->vertex((i + 3) & 3)->info().archive_number},
             n, n->index(c)};
      if (CGAL::orientation(c->vertex((i + 1) & 3)->point(), c->vertex((i + 2) & 3)->point(),
                            c->vertex((i + 3) & 3)->point(), c->vertex(i)->point()) == CGAL::NEGATIVE)
        std::swap(f.around[1], f.around[2]);
      faces_.push_back(f);
    }
  }
  return true;
}

bool HoleRefill::plan(const OccupiedRoom* room) {
  if (!collected_) return false;
  const std::vector<Vertex_handle>& around = around_;
  // Their triangulation (vertex id = number in `around`), inserted in spatial order. Once in three
  // dimensions it makes its cells in `room` (cell_room.hpp).
  core::Delaunay local;
  std::optional<CellRoomLoan> loan;
  {
    std::vector<std::uint32_t> order(around.size());
    std::iota(order.begin(), order.end(), std::uint32_t{0});
    auto point_of = boost::make_function_property_map<std::uint32_t>(
        [&](std::uint32_t k) -> const core::Point& { return around[k]->point(); });
    CGAL::spatial_sort(order.begin(), order.end(),
                       CGAL::Spatial_sort_traits_adapter_3<core::Kernel, decltype(point_of)>(point_of));
    Cell_handle hint;
    for (std::uint32_t k : order) {
      Vertex_handle v = local.insert(around[k]->point(), hint);
      v->info().id = k;
      hint = v->cell();
      if (room && !loan && local.dimension() == 3) loan.emplace(room->cells, local, room->made);
    }
  }
  if (local.dimension() < 3 || local.number_of_vertices() != around.size()) return false;
  // The boundary facets by their least vertex number (a counting sort, 4 bytes a facet and a
  // vertex, where a hash table of their keys took 40 to 72 bytes a facet beside the old cells'
  // room: the 16M stream's largest plan); each is a facet of the local triangulation, found by
  // one pass over its finite cells (every facet has one) among the few boundary facets of its
  // least vertex. CGAL's is_facet walks a vertex's cells each time; sorting every local facet to
  // search them cost more than the local triangulation itself.
  using Triple = std::array<std::uint32_t, 3>;
  auto sorted_triple = [](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    if (a > b) std::swap(a, b);
    if (b > c) std::swap(b, c);
    if (a > b) std::swap(a, b);
    return Triple{a, b, c};
  };
  struct LocalFacet {
    Cell_handle cell;
    int index = 0;
  };
  const std::vector<Face>& faces = faces_;
  auto corners = [&](std::uint32_t k) { return sorted_triple(faces[k].around[0], faces[k].around[1], faces[k].around[2]); };
  std::vector<LocalFacet> local_facet(faces.size());
  {
    // Filled by least vertex v, end[v] ends v's facets, which begin where v - 1's end.
    std::vector<std::uint32_t> end(around.size() + 1, 0), by_least(faces.size());
    for (std::uint32_t k = 0; k < faces.size(); ++k) ++end[corners(k)[0] + 1];
    std::partial_sum(end.begin(), end.end(), end.begin());
    for (std::uint32_t k = 0; k < faces.size(); ++k) by_least[end[corners(k)[0]]++] = k;
    auto facets_of = [&](std::uint32_t v) { return std::make_pair(v == 0 ? 0 : end[v - 1], end[v]); };
    for (std::uint32_t v = 0; v < around.size(); ++v) {
      const auto [first, last] = facets_of(v);
      for (std::uint32_t a = first; a < last; ++a)
        for (std::uint32_t b = a + 1; b < last; ++b)
          if (corners(by_least[a]) == corners(by_least[b])) return false;  // two boundary facets on the same vertices
    }
    for (auto c = local.finite_cells_begin(); c != local.finite_cells_end(); ++c) {
      if (loan && !loan->own(c)) continue;
      for (int i = 0; i < 4; ++i) {
        const Triple t = sorted_triple(c->vertex((i + 1) & 3)->info().id, c->vertex((i + 2) & 3)->info().id,
                                       c->vertex((i + 3) & 3)->info().id);
        const auto [first, last] = facets_of(t[0]);
        for (std::uint32_t a = first; a < last; ++a) {
          const std::uint32_t k = by_least[a];
          if (local_facet[k].cell == Cell_handle() && corners(k) == t) local_facet[k] = {c, i};
        }
      }
    }
    heap_at_plan_ = heap_in_use();
  }

  // The local cells that fill the hole, numbered (their scratch) in the order they are found.
  std::vector<Cell_handle> inside;
  auto fill = [&](Cell_handle t) {
    t->info().bits |= kFiller;
    t->info().set_scratch(static_cast<std::uint32_t>(inside.size()));
    inside.push_back(t);
  };
  // Each boundary facet is a facet of the local triangulation; its cell on the hole's side (the
  // side of the hole cell's fourth vertex) is a filler, and the facet stops the search below.
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const Face& f = faces[k];
    const Cell_handle c = local_facet[k].cell;
    const int m = local_facet[k].index;
    if (c == Cell_handle()) return false;
    const core::Point& p0 = around[f.around[0]]->point();
    const core::Point& p1 = around[f.around[1]]->point();
    const core::Point& p2 = around[f.around[2]]->point();
    auto on_hole_side = [&](Cell_handle t, int opposite) {
      return !local.is_infinite(t) && CGAL::orientation(p0, p1, p2, t->vertex(opposite)->point()) == CGAL::POSITIVE;
    };
    Cell_handle other = c->neighbor(m);
    const int back = other->index(c);
    const bool here = on_hole_side(c, m), there = on_hole_side(other, back);
    if (here == there) return false;
    Cell_handle filler = here ? c : other;
    const int facet = here ? m : back;
    if (filler->info().bits & (1u << facet)) return false;  // two boundary facets in one place
    filler->info().bits |= std::uint16_t(1u << facet);
    if (!(filler->info().bits & kFiller)) fill(filler);
    boundary_.push_back({filler->info().scratch(), facet});
  }
  // Every kept vertex lies on the boundary or inside the hole, so some filler has it.
  std::vector<bool> covered(around.size(), false);
  for (std::size_t next = 0; next < inside.size(); ++next) {
    Cell_handle t = inside[next];
    for (int k = 0; k < 4; ++k) covered[t->vertex(k)->info().id] = true;
    for (int i = 0; i < 4; ++i) {
      if (t->info().bits & (1u << i)) continue;
      Cell_handle n = t->neighbor(i);
      if (local.is_infinite(n)) return false;  // the boundary does not close: not a hole's
      if (!(n->info().bits & kFiller)) fill(n);
    }
  }
  if (std::find(covered.begin(), covered.end(), false) != covered.end()) return false;
  fillers_.reserve(inside.size());
  for (Cell_handle t : inside) {
    Filler f;
    for (int i = 0; i < 4; ++i) {
      f.vertex[i] = around[t->vertex(i)->info().id];
      f.neighbour[i] = (t->info().bits & (1u << i)) ? kBoundary : t->neighbor(i)->info().scratch();
    }
    fillers_.push_back(f);
  }
  core::release(around_);
  possible_ = true;
  return true;
}

std::vector<Cell_handle> HoleRefill::apply() {
  applied_ = true;
  auto& tds = dt_.tds();
  std::vector<Cell_handle> made;
  made.reserve(fillers_.size());
  for (const Filler& f : fillers_) made.push_back(tds.create_cell(f.vertex[0], f.vertex[1], f.vertex[2], f.vertex[3]));
  for (std::size_t k = 0; k < fillers_.size(); ++k)
    for (int i = 0; i < 4; ++i)
      if (fillers_[k].neighbour[i] != kBoundary) made[k]->set_neighbor(i, made[fillers_[k].neighbour[i]]);
  for (std::size_t k = 0; k < boundary_.size(); ++k) {
    const Boundary& b = boundary_[k];
    const Face& f = faces_[k];
    Cell_handle c = made[b.filler];
    c->set_neighbor(b.filler_index, f.kept);
    f.kept->set_neighbor(f.kept_index, c);
    for (int j = 1; j < 4; ++j) c->vertex((b.filler_index + j) & 3)->set_cell(f.kept);
  }
  // A kept vertex with no kept cell left lies inside the hole: a filler holds it.
  for (Cell_handle c : made)
    for (int k = 0; k < 4; ++k)
      if (c->vertex(k)->cell()->info().bits & mark_) c->vertex(k)->set_cell(c);
  for (Cell_handle c : hole_) tds.delete_cell(c);
  for (Vertex_handle v : going_) tds.delete_vertex(v);
  return made;
}

}  // namespace convect::streaming
