#include "convect/core/delaunay_insertion.hpp"

#include <CGAL/spatial_sort.h>

#include <boost/iterator/function_output_iterator.hpp>

#include <algorithm>
#include <numeric>
#include <string>

#include "convect/core/error.hpp"

namespace convect::core {
namespace {

/// Spatial-sort traits over indices into the input, so that sorting moves 4-byte indices.
struct IndexSortTraits {
  const std::vector<Vec3>* pts;
  using Point_3 = std::uint32_t;
  template <int Axis>
  struct Less {
    const std::vector<Vec3>* p;
    double at(std::uint32_t i) const { return Axis == 0 ? (*p)[i].x : Axis == 1 ? (*p)[i].y : (*p)[i].z; }
    bool operator()(std::uint32_t a, std::uint32_t b) const { return at(a) < at(b); }
  };
  using Less_x_3 = Less<0>;
  using Less_y_3 = Less<1>;
  using Less_z_3 = Less<2>;
  Less_x_3 less_x_3_object() const { return {pts}; }
  Less_y_3 less_y_3_object() const { return {pts}; }
  Less_z_3 less_z_3_object() const { return {pts}; }
};

/// Inserts p as dt.insert(p, hint) does, showing `observer` the hole (dimension 3; `hole` is
/// scratch). Returns the vertex at p, new or not.
Vertex_handle insert_observed(Delaunay& dt, const Point& p, Cell_handle hint, HoleObserver& observer,
                              std::vector<Cell_handle>& hole) {
  Delaunay::Locate_type type;
  int li = 0, lj = 0;
  Cell_handle c = dt.locate(p, type, li, lj, hint);
  if (type == Delaunay::VERTEX) return c->vertex(li);
  hole.clear();
  Delaunay::Facet first(Cell_handle(), 0);
  dt.find_conflicts(p, c, boost::make_function_output_iterator([&](const Delaunay::Facet& f) {
                      if (first.first == Cell_handle()) first = f;
                      observer.boundary_facet(f.first, f.second);
                    }),
                    std::back_inserter(hole));
  Vertex_handle v = dt.insert_in_hole(p, hole.begin(), hole.end(), first.first, first.second);
  observer.inserted(v);
  return v;
}

}  // namespace

std::vector<std::uint32_t> spatial_order(const std::vector<Vec3>& points) {
  std::vector<std::uint32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0u);
  CGAL::spatial_sort(order.begin(), order.end(), IndexSortTraits{&points});
  return order;
}

std::uint64_t insert_points(Delaunay& dt, const std::vector<Vec3>& points, const std::vector<std::uint32_t>* ids,
                            std::uint32_t first_id, std::vector<Vertex_handle>* created,
                            const ProgressCallback& progress, HoleObserver* observer) {
  const std::vector<std::uint32_t> order = spatial_order(points);
  std::uint64_t duplicates = 0;
  std::vector<Cell_handle> hole;
  Cell_handle hint = dt.dimension() == 3 ? dt.infinite_vertex()->cell() : Cell_handle();
  constexpr std::size_t kReportEvery = 1u << 16;
  for (std::size_t n = 0; n < order.size(); ++n) {
    const Vec3& p = points[order[n]];
    const std::uint32_t id = ids ? (*ids)[order[n]] : first_id + order[n];
    const std::size_t before = dt.number_of_vertices();
    const Point at(p.x, p.y, p.z);
    Vertex_handle v = observer && dt.dimension() == 3 ? insert_observed(dt, at, hint, *observer, hole) : dt.insert(at, hint);
    if (dt.number_of_vertices() == before) {
      ++duplicates;
      v->info().id = std::min(v->info().id, id);  // keep the first occurrence in input order
    } else {
      v->info().id = id;
      if (created) created->push_back(v);
    }
    hint = v->cell();
    if (progress && (n + 1) % kReportEvery == 0) progress({"delaunay", n + 1, order.size()});
  }
  if (progress) progress({"delaunay", order.size(), order.size()});
  return duplicates;
}

void require_dimension_3(const Delaunay& dt) {
  if (dt.dimension() < 3)
    throw InvalidInput("fewer than 4 affinely independent points: the " + std::to_string(dt.number_of_vertices()) +
                       " distinct input points span only dimension " + std::to_string(std::max(dt.dimension(), 0)));
}

}  // namespace convect::core
