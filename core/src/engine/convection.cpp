#include "convect/core/convection.hpp"

#include <algorithm>
#include <cmath>

#include "convect/core/error.hpp"
#include "convect/core/predicates.hpp"

namespace convect::core {
namespace {

/// The vertices of facet i of c in the order whose normal points away from c->vertex(i):
/// for a positively oriented cell, (i+1, i+2, i+3) is outward when i is even.
std::array<Vertex_handle, 3> outward_facet(Cell_handle c, int i) {
  Vertex_handle a = c->vertex((i + 1) & 3), b = c->vertex((i + 2) & 3), d = c->vertex((i + 3) & 3);
  if (i % 2 == 0) return {a, b, d};
  return {a, d, b};
}

}  // namespace

Convection::Convection(Delaunay& dt, ConvectionParams params)
    : dt_(dt),
      params_(params),
      squared_ratio_(params.pocket_ratio * params.pocket_ratio) {
  if (dt.dimension() != 3) throw InvalidInput("convection needs a triangulation of dimension 3");
  if (!(params.pocket_ratio >= 0) || !std::isfinite(params.pocket_ratio))
    throw InvalidInput("pocket ratio must be a finite number >= 0");
  if (params.pocket_k < 1 || params.pocket_k > 64) throw InvalidInput("pocket k must be in [1, 64]");
  if (params.pocket_ratio > 0) {
    std::vector<KNearest::Coords> points;
    points.reserve(dt.number_of_vertices());
    for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
      points.push_back({v->point().x(), v->point().y(), v->point().z()});
    nearest_ = std::make_unique<KNearest>(std::move(points));
  }
  // The result has about two facets per vertex, each rejected once.
  rejected_.reserve(3 * dt.number_of_vertices());
  front_.reserve(dt.number_of_vertices());
  // Section 3.2: the evolving surface starts on the convex hull, oriented inward.
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    c->info() = 0;
    if (!dt.is_infinite(c)) continue;
    c->info() = kSwept;
    front_.push_back({c, c->index(dt.infinite_vertex())});
  }
}

double Convection::squared_rho(Vertex_handle v) {
  double& cached = v->info().squared_rho;
  if (std::isnan(cached)) cached = nearest_->kth_other_squared_distance({v->point().x(), v->point().y(), v->point().z()}, params_.pocket_k);
  return cached;
}

bool Convection::openable(const HalfFacet& h) {
  ++counts_.tests;
  Cell_handle hidden = h.hidden();
  const Point& a = h.cell->vertex((h.index + 1) & 3)->point();
  const Point& b = h.cell->vertex((h.index + 2) & 3)->point();
  const Point& c = h.cell->vertex((h.index + 3) & 3)->point();
  if (!dt_.is_infinite(hidden)) {
    const Point& d = hidden->vertex(hidden->index(h.cell))->point();
    if (in_diametral_sphere(a, b, c, d)) return true;
  }
  if (squared_ratio_ <= 0) return false;
  const double rho2 = std::min({squared_rho(h.cell->vertex((h.index + 1) & 3)),
                                squared_rho(h.cell->vertex((h.index + 2) & 3)),
                                squared_rho(h.cell->vertex((h.index + 3) & 3))});
  return CGAL::squared_radius(a, b, c) > squared_ratio_ * rho2;
}

void Convection::mark_open(const HalfFacet& h) {
  Cell_handle n = h.hidden();
  h.cell->info() |= CellState(1u << h.index);
  n->info() |= CellState(1u << n->index(h.cell));
}

void Convection::sweep(Cell_handle c, int entered_through) {
  c->info() |= kSwept;
  ++counts_.swept_cells;
  for (int i = 0; i < 4; ++i)
    if (i != entered_through) front_.push_back({c, i});
}

void Convection::shrink(ConvectionObserver* observer, const ProgressCallback& progress) {
  const std::uint64_t cells = dt_.number_of_finite_cells();
  for (std::uint64_t pops = 1; !front_.empty(); ++pops) {
    if (progress && pops % (1u << 18) == 0) progress({"convection", counts_.swept_cells, cells});
    HalfFacet h = front_.back();
    front_.pop_back();
    if (open(h.cell, h.index)) continue;
    if (!openable(h)) {
      rejected_.push_back(h);  // on the result unless its hidden cell is swept and opened later
      continue;
    }
    Cell_handle hidden = h.hidden();
    if (swept(hidden)) {
      if (observer) observer->before_collapse(h);
      mark_open(h);
      ++counts_.collapses;
      if (observer) observer->after_collapse(h);
    } else {
      if (observer) observer->before_open(h);
      mark_open(h);
      sweep(hidden, hidden->index(h.cell));
      if (observer) observer->after_open(h);
    }
  }
  if (progress) progress({"convection", cells, cells});
}

std::vector<RawTriangle> Convection::raw_surface() const {
  // Every facet of the result was tested from a swept side and rejected: scanning the rejected
  // half-facets finds them all without visiting the whole triangulation.
  std::vector<RawTriangle> out;
  out.reserve(rejected_.size());
  auto id = [&](Vertex_handle v) {
    return dt_.is_infinite(v) ? std::numeric_limits<std::uint64_t>::max() : std::uint64_t(v->info().id);
  };
  for (const HalfFacet& h : rejected_) {
    Cell_handle hidden = h.hidden();
    const int back = hidden->index(h.cell);
    if (!swept(hidden)) {
      // Oriented away from the unswept side: as facet `back` of the unswept cell, outward.
      out.push_back({outward_facet(hidden, back), false});
    } else if (!open(h.cell, h.index) && id(h.cell->vertex(h.index)) < id(hidden->vertex(back))) {
      // Thin facet, rejected from both sides: written once, from the side whose opposite vertex
      // has the smaller id (away from that vertex).
      out.push_back({outward_facet(h.cell, h.index), true});
    }
  }
  return out;
}

}  // namespace convect::core
