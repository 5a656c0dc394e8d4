#include "cell_archive.hpp"

#include <CGAL/Spatial_sort_traits_adapter_3.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>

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

CellArchive::CellArchive(const core::Delaunay& dt, const std::function<bool(Vertex_handle)>& keep,
                         std::uint16_t filler)
    : filler_(filler) {
  kept_.reserve(dt.number_of_vertices());
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    if (!keep(v)) {
      v->info().archive_number = kNotKept;
      continue;
    }
    v->info().archive_number = static_cast<std::uint32_t>(kept_.size());
    kept_.emplace_back(v->point(), v->info());
  }
  dt.infinite_vertex()->info().archive_number = static_cast<std::uint32_t>(kept_.size());
  // Two passes, so that the archive is allocated once at its size.
  auto archived = [&](Cell_handle c) {
    if (c->info().bits == filler_) return false;
    for (int i = 0; i < 4; ++i)
      if (number(c->vertex(i)) == kNotKept) return false;
    return true;
  };
  std::size_t count = 0;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) count += archived(c);
  entries_.reserve(count);
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    if (!archived(c)) continue;
    std::array<int, 4> position;
    const Key key = sorted(c, position);
    entries_.push_back({key, reindex(c->info().bits, position), kNoTicket});
  }
  std::sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) { return a.key < b.key; });
}

CellArchive::Key CellArchive::sorted(Cell_handle c, std::array<int, 4>& position) const {
  std::array<std::pair<std::uint32_t, int>, 4> by_number;
  for (int i = 0; i < 4; ++i) by_number[i] = {number(c->vertex(i)), i};
  std::sort(by_number.begin(), by_number.end());
  Key k;
  for (int m = 0; m < 4; ++m) {
    k[m] = by_number[m].first;
    position[by_number[m].second] = m;
  }
  return k;
}

std::vector<CellArchive::Entry>::iterator CellArchive::find(const Key& k) {
  auto e = std::lower_bound(entries_.begin(), entries_.end(), k, [](const Entry& a, const Key& b) { return a.key < b; });
  return e != entries_.end() && e->key == k ? e : entries_.end();
}

std::uint32_t CellArchive::name(Cell_handle c) {
  std::array<int, 4> position;
  auto e = find(sorted(c, position));
  if (e == entries_.end()) throw std::logic_error("CellArchive::name: the cell was not archived");
  if (e->ticket == kNoTicket) {
    e->ticket = static_cast<std::uint32_t>(named_.size());
    named_.emplace_back();
  }
  return e->ticket;
}

bool CellArchive::spans_three_dimensions() const {
  // Four affinely independent points among the kept ones: a second point, a third off their
  // line, a fourth off their plane.
  const auto n = kept_.size();
  std::size_t i = 1, j, k;
  while (i < n && kept_[i].first == kept_[0].first) ++i;
  for (j = i + 1; j < n && CGAL::collinear(kept_[0].first, kept_[i].first, kept_[j].first); ++j) {}
  for (k = j + 1; k < n && CGAL::coplanar(kept_[0].first, kept_[i].first, kept_[j].first, kept_[k].first); ++k) {}
  return k < n;
}

void CellArchive::rebuild(core::Delaunay& dt) {
  const Vertex_handle old_infinite = dt.infinite_vertex();
  const std::uint32_t infinite = number(old_infinite);
  dt.clear();
  std::vector<core::Point> points(kept_.size());
  for (std::size_t n = 0; n < kept_.size(); ++n) points[n] = kept_[n].first;
  std::vector<std::size_t> order(kept_.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  auto by_index = CGAL::make_property_map(points);
  CGAL::spatial_sort(order.begin(), order.end(), CGAL::Spatial_sort_traits_adapter_3<core::Kernel, decltype(by_index)>(by_index));
  vertex_.assign(kept_.size() + 1, Vertex_handle());
  Cell_handle hint;
  for (std::size_t n : order) {
    Vertex_handle v = dt.insert(points[n], hint);
    v->info() = kept_[n].second;
    v->info().archive_number = static_cast<std::uint32_t>(n);
    vertex_[n] = v;
    hint = v->cell();
  }
  vertex_[infinite] = dt.infinite_vertex();
  dt.infinite_vertex()->info().archive_number = infinite;
  kept_ = {};
}

std::uint16_t CellArchive::adopt(Cell_handle c) {
  std::array<int, 4> position;
  auto e = find(sorted(c, position));
  if (e == entries_.end()) return filler_;
  if (e->ticket != kNoTicket) named_[e->ticket] = c;
  std::array<int, 4> index;  // of the vertex at each key position
  for (int i = 0; i < 4; ++i) index[position[i]] = i;
  return reindex(e->bits, index);
}

}  // namespace convect::streaming
