#include "convect/core/convection.hpp"

#include <algorithm>
#include <cmath>

#include "convect/core/error.hpp"
#include "convect/core/predicates.hpp"

namespace convect::core {
namespace {

/// rho over all vertices of a complete triangulation, from an exact kd-tree.
class KdTreeDensity : public DensitySource {
 public:
  KdTreeDensity(const Delaunay& dt, int k) : k_(k), tree_(vertex_coords(dt)) {}
  std::optional<double> squared_rho(Vertex_handle v) override {
    double& cached = v->info().squared_rho;
    if (std::isnan(cached)) cached = tree_.kth_other_squared_distance({v->point().x(), v->point().y(), v->point().z()}, k_);
    return cached;
  }

 private:
  static std::vector<KNearest::Coords> vertex_coords(const Delaunay& dt) {
    std::vector<KNearest::Coords> points;
    points.reserve(dt.number_of_vertices());
    for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
      points.push_back({v->point().x(), v->point().y(), v->point().z()});
    return points;
  }
  int k_;
  KNearest tree_;
};

}  // namespace

std::array<Vertex_handle, 3> outward_facet(Cell_handle c, int i) {
  // For a positively oriented cell, (i+1, i+2, i+3) is outward when i is even.
  Vertex_handle a = c->vertex((i + 1) & 3), b = c->vertex((i + 2) & 3), d = c->vertex((i + 3) & 3);
  if (i % 2 == 0) return {a, b, d};
  return {a, d, b};
}

Convection::Convection(Delaunay& dt, ConvectionParams params, Regime regime, DensitySource* density)
    : dt_(dt), params_(params), regime_(regime), squared_ratio_(params.pocket_ratio * params.pocket_ratio),
      density_(density) {
  if (dt.dimension() != 3) throw InvalidInput("convection needs a triangulation of dimension 3");
  if (!(params.pocket_ratio >= 0) || !std::isfinite(params.pocket_ratio))
    throw InvalidInput("pocket ratio must be a finite number >= 0");
  if (params.pocket_k < 1 || params.pocket_k > 64) throw InvalidInput("pocket k must be in [1, 64]");
  if (params.pocket_ratio > 0 && density_ == nullptr) {
    own_density_ = std::make_unique<KdTreeDensity>(dt, params.pocket_k);
    density_ = own_density_.get();
  }
  if (regime == Regime::streaming) {
    for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) c->info().bits = 0;
    return;
  }
  // The result has about two facets per vertex, each rejected once.
  rejected_.reserve(3 * dt.number_of_vertices());
  front_.reserve(dt.number_of_vertices());
  // Section 3.2: the evolving surface starts on the convex hull, oriented inward.
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
    c->info().bits = kFinal;
    if (dt.is_infinite(c)) finalize(c);
  }
}

void Convection::finalize(Cell_handle c) {
  c->info().bits |= kFinal;
  if (!dt_.is_infinite(c)) return;
  c->info().bits |= kSwept;
  front_.push_back({c, c->index(dt_.infinite_vertex())});
}

void Convection::retry_pending() {
  front_.insert(front_.end(), pending_.begin(), pending_.end());
  pending_.clear();
}

Convection::Openness Convection::openable(const HalfFacet& h) {
  ++counts_.tests;
  Cell_handle hidden = h.hidden();
  const Point& a = h.vertex(0)->point();
  const Point& b = h.vertex(1)->point();
  const Point& c = h.vertex(2)->point();
  if (!dt_.is_infinite(hidden)) {
    const Point& d = hidden->vertex(hidden->index(h.cell))->point();
    if (in_diametral_sphere(a, b, c, d)) return Openness::yes;
  }
  return density_openness(h.vertex(0), h.vertex(1), h.vertex(2));
}

Convection::Openness Convection::density_openness(Vertex_handle a, Vertex_handle b, Vertex_handle c) {
  if (squared_ratio_ <= 0) return Openness::no;
  double rho2 = std::numeric_limits<double>::infinity();
  for (Vertex_handle v : {a, b, c}) {
    const std::optional<double> r = density_->squared_rho(v);
    if (!r) return Openness::unknown;
    rho2 = std::min(rho2, *r);
  }
  return CGAL::squared_radius(a->point(), b->point(), c->point()) > squared_ratio_ * rho2 ? Openness::yes
                                                                                          : Openness::no;
}

void Convection::mark_open(const HalfFacet& h) {
  Cell_handle n = h.hidden();
  h.cell->info().bits |= std::uint16_t(1u << h.index);
  n->info().bits |= std::uint16_t(1u << n->index(h.cell));
}

void Convection::sweep(Cell_handle c, int entered_through) {
  c->info().bits |= kSwept;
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
    Cell_handle hidden = h.hidden();
    if (!final(hidden)) {
      pending_.push_back(h);
      continue;
    }
    const Openness openness = openable(h);
    if (openness == Openness::unknown) {
      pending_.push_back(h);
      continue;
    }
    if (openness == Openness::no) {
      h.cell->info().bits |= std::uint16_t(1u << (4 + h.index));
      if (regime_ == Regime::in_core) rejected_.push_back(h);  // on the result unless hidden is swept later
      if (observer) observer->after_reject(h);
      continue;
    }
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
