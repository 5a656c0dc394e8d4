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

bool sample_in_half_ball_by_scan(const Delaunay& dt, const Point& a, const Point& b, const Point& c,
                                 CGAL::Orientation side) {
  // Vertices farther from the ball's center than its radius by more than rounding can bear are
  // skipped before the exact tests.
  const Point center = CGAL::circumcenter(a, b, c);
  const double radius = std::sqrt(CGAL::squared_radius(a, b, c));
  const double slack = 1e-9 * (radius + std::abs(center.x()) + std::abs(center.y()) + std::abs(center.z()));
  const double reach2 = (radius + slack) * (radius + slack);
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    if (v->info().scaffold || CGAL::squared_distance(v->point(), center) > reach2) continue;
    if (CGAL::orientation(a, b, c, v->point()) == side && in_diametral_sphere(a, b, c, v->point())) return true;
  }
  return false;
}

std::array<Vertex_handle, 3> outward_facet(Cell_handle c, int i) {
  // For a positively oriented cell, (i+1, i+2, i+3) is outward when i is even.
  Vertex_handle a = c->vertex((i + 1) & 3), b = c->vertex((i + 2) & 3), d = c->vertex((i + 3) & 3);
  if (i % 2 == 0) return {a, b, d};
  return {a, d, b};
}

Convection::Convection(Delaunay& dt, ConvectionParams params, Regime regime, DensitySource* density,
                       const LaterPoints* later)
    : dt_(dt), params_(params), regime_(regime), squared_ratio_(params.pocket_ratio * params.pocket_ratio),
      density_(density), later_(later) {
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
  front_.push_back(HalfFacet{c, c->index(dt_.infinite_vertex())});
}

void Convection::retry_pending() {
  front_.insert(front_.end(), pending_.begin(), pending_.end());
  pending_.clear();
}

Convection::Openness Convection::openable(const HalfFacet& h, Rho rho) {
  ++counts_.tests;
  Cell_handle hidden = h.hidden();
  if (hidden->info().bits & kSealed) return Openness::no;
  if (h.vertex(0)->info().scaffold || h.vertex(1)->info().scaffold || h.vertex(2)->info().scaffold) {
    ++counts_.scaffold_tests;
    return Openness::yes;
  }
  const Point& a = h.vertex(0)->point();
  const Point& b = h.vertex(1)->point();
  const Point& c = h.vertex(2)->point();
  if (!dt_.is_infinite(hidden)) {
    Vertex_handle apex = hidden->vertex(hidden->index(h.cell));
    if (apex->info().scaffold) ++counts_.scaffold_tests;
    if (in_diametral_sphere(a, b, c, apex->point()) && (!apex->info().scaffold || sample_in_half_ball(h)))
      return Openness::yes;
  }
  return density_openness(h.vertex(0), h.vertex(1), h.vertex(2), rho);
}

bool Convection::sample_in_half_ball(const HalfFacet& h) {
  // Breadth-first over the cells that may meet the open half-ball: a cell with a vertex strictly
  // on the hidden side whose circumball meets the diametral ball (a cell lies in its circumball).
  // The half-ball is convex, so the cells meeting it are connected through facets, and every
  // point inside it is a vertex of one of them. A sliver's ball may hold most of the band (the
  // 1M terrain stream: 69 searches visited 15M cells, up to 608,762 for one): once the search
  // has taken a quarter as many cells as there are vertices (a cell costs several vertices'
  // tests), every vertex is asked instead.
  const Point& a = h.vertex(0)->point();
  const Point& b = h.vertex(1)->point();
  const Point& c = h.vertex(2)->point();
  Cell_handle hidden = h.hidden();
  const CGAL::Orientation side = CGAL::orientation(a, b, c, hidden->vertex(hidden->index(h.cell))->point());
  const Point center = CGAL::circumcenter(a, b, c);
  const double radius = std::sqrt(CGAL::squared_radius(a, b, c));
  std::vector<Cell_handle>& queue = ball_queue_;
  queue.assign(1, hidden);
  ball_seen_.clear();
  ball_seen_.insert(h.cell);
  ball_seen_.insert(hidden);
  const std::size_t budget = std::max<std::size_t>(64, dt_.number_of_vertices() / 4);
  for (std::size_t q = 0; q < queue.size(); ++q) {
    if (q == budget) {
      ++counts_.half_ball_scans;
      return end_half_ball_search(sample_in_half_ball_by_scan(dt_, a, b, c, side));
    }
    Cell_handle t = queue[q];  // finite
    std::array<bool, 4> beyond;  // each vertex of t strictly on the hidden side
    for (int i = 0; i < 4; ++i) {
      Vertex_handle v = t->vertex(i);
      beyond[i] = CGAL::orientation(a, b, c, v->point()) == side;
      if (beyond[i] && !v->info().scaffold && in_diametral_sphere(a, b, c, v->point()))
        return end_half_ball_search(true);
    }
    for (int i = 0; i < 4; ++i) {
      Cell_handle n = t->neighbor(i);
      if (dt_.is_infinite(n) || !ball_seen_.insert(n)) continue;
      // n has the three vertices of t other than vertex i, and one more.
      bool on_side = false;
      for (int k = 0; k < 4; ++k) on_side = on_side || (k != i && beyond[k]);
      if (!on_side) on_side = CGAL::orientation(a, b, c, n->vertex(n->index(t))->point()) == side;
      if (!on_side) continue;
      const Point cc = CGAL::circumcenter(n->vertex(0)->point(), n->vertex(1)->point(), n->vertex(2)->point(),
                                          n->vertex(3)->point());
      const double reach = radius + std::sqrt(CGAL::squared_distance(cc, n->vertex(0)->point()));
      if (std::sqrt(CGAL::squared_distance(cc, center)) <= reach * (1 + 1e-9)) queue.push_back(n);
    }
  }
  return end_half_ball_search(false);
}

bool Convection::end_half_ball_search(bool found) {
  ball_seen_.release();
  if (ball_queue_.capacity() > CellSet::kKept) std::vector<Cell_handle>().swap(ball_queue_);
  return found;
}

Convection::Openness Convection::density_openness(Vertex_handle a, Vertex_handle b, Vertex_handle c, Rho rho) {
  if (squared_ratio_ <= 0) return Openness::no;
  // The largest rho decides: one final rho large enough keeps the facet closed whatever the
  // others turn out to be, so "no" is certain before every rho is.
  const double radius2 = CGAL::squared_radius(a->point(), b->point(), c->point());
  bool unknown = false;
  for (Vertex_handle v : {a, b, c}) {
    const std::optional<double> r =
        rho == Rho::now ? std::optional<double>(density_->squared_rho_now(v)) : density_->squared_rho(v);
    if (!r)
      unknown = true;
    else if (radius2 <= squared_ratio_ * *r)
      return Openness::no;
  }
  return unknown ? Openness::unknown : Openness::yes;
}

void Convection::mark_open(const HalfFacet& h) {
  Cell_handle n = h.hidden();
  h.cell->info().bits |= std::uint16_t(1u << h.index);
  n->info().bits |= std::uint16_t(1u << n->index(h.cell));
}

void Convection::reject(const HalfFacet& h, ConvectionObserver* observer) {
  h.cell->info().bits |= std::uint16_t(1u << (4 + h.index));
  if (regime_ == Regime::in_core) rejected_.push_back(h);  // on the result unless hidden is swept later
  if (observer) observer->after_reject(h);
}

bool Convection::half_ball_settled(const HalfFacet& h) const {
  const Point& a = h.vertex(0)->point();
  const Point& b = h.vertex(1)->point();
  const Point& c = h.vertex(2)->point();
  // The center is rounded: a relative margin covers it.
  const double r = std::sqrt(CGAL::squared_radius(a, b, c)) * (1 + 1e-9);
  return later_->cannot_enter(CGAL::circumcenter(a, b, c), r * r);
}

void Convection::sweep(Cell_handle c, int entered_through) {
  c->info().bits |= kSwept;
  ++counts_.swept_cells;
  for (int i = 0; i < 4; ++i)
    if (i != entered_through) {
      front_.push_back(HalfFacet{c, i});
      __builtin_prefetch(&*c->neighbor(i));
    }
}

void Convection::shrink(ConvectionObserver* observer, const ProgressCallback& progress) {
  const std::uint64_t cells = dt_.number_of_finite_cells();
  for (std::uint64_t pops = 1; !front_.empty(); ++pops) {
    if (progress && pops % (1u << 18) == 0) progress({"convection", counts_.swept_cells, cells});
    const HalfFacet h = front_.back().unpack();
    front_.pop_back();
    if (!front_.empty()) {
      const HalfFacet next = front_.back().unpack();
      Cell_handle n = next.hidden();
      __builtin_prefetch(&*n->vertex(n->index(next.cell)));
    }
    if (open(h.cell, h.index)) continue;
    Cell_handle hidden = h.hidden();
    if (!final(hidden) && !(hidden->info().bits & kSealed)) {
      // The half-ball's content is certain once no later point can enter it; rejecting needs no
      // more than that, opening needs the final cell to sweep. (A sealed cell, which the
      // streaming engine may seal before it is final, rejects at once.)
      if (later_ && !dt_.is_infinite(hidden) && half_ball_settled(h) && openable(h) == Openness::no) {
        reject(h, observer);
      } else {
        pending_.push_back(h);
      }
      continue;
    }
    const Openness openness = openable(h);
    if (openness == Openness::unknown) {
      pending_.push_back(h);
      continue;
    }
    if (openness == Openness::no) {
      reject(h, observer);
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

void Convection::raw_surface(const std::function<void(const RawTriangle&)>& visit) const {
  // Every facet of the result was tested from a swept side and rejected: scanning the rejected
  // half-facets finds them all without visiting the whole triangulation.
  auto id = [&](Vertex_handle v) {
    return dt_.is_infinite(v) ? std::numeric_limits<std::uint64_t>::max() : std::uint64_t(v->info().id);
  };
  // Memory-bound: the cells of later half-facets are fetched ahead.
  constexpr std::size_t kAhead = 8;
  for (std::size_t r = 0; r < rejected_.size(); ++r) {
    if (r + 2 * kAhead < rejected_.size()) __builtin_prefetch(&*rejected_[r + 2 * kAhead].cell());
    if (r + kAhead < rejected_.size()) __builtin_prefetch(&*rejected_[r + kAhead].unpack().hidden());
    const HalfFacet h = rejected_[r].unpack();
    Cell_handle hidden = h.hidden();
    const int back = hidden->index(h.cell);
    if (!swept(hidden)) {
      // Oriented away from the unswept side: as facet `back` of the unswept cell, outward.
      visit({outward_facet(hidden, back), false, hidden});
    } else if (!open(h.cell, h.index) && id(h.cell->vertex(h.index)) < id(hidden->vertex(back))) {
      // Thin facet, rejected from both sides: written once, from the side whose opposite vertex
      // has the smaller id (away from that vertex).
      visit({outward_facet(h.cell, h.index), true, Cell_handle()});
    }
  }
}

}  // namespace convect::core
