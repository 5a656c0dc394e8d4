#include "convect/core/local_density.hpp"

#include <algorithm>
#include <numeric>

namespace convect::core {
namespace {

constexpr std::size_t kLeafSize = 8;

}  // namespace

/// The m nearest points seen so far (their squared distances and tree positions), nearest first;
/// of two at one distance, the lexicographically smaller first.
struct KNearest::Best {
  Best(int m, const std::vector<Coords>& points) : capacity(m), points(points) {}
  int capacity;
  const std::vector<Coords>& points;
  int size = 0;
  double d[65];
  std::size_t at[65];
  bool full() const { return size == capacity; }
  double worst() const { return d[size - 1]; }
  bool before(double x, std::size_t i, int slot) const {
    return x < d[slot] || (x == d[slot] && points[i] < points[at[slot]]);
  }
  /// Keeps point i at squared distance x if it is among the m nearest so far (most are not: that
  /// test comes first, apart).
  void offer(double x, std::size_t i) {
    if (full() && x > d[size - 1]) return;
    insert(x, i);
  }
  void insert(double x, std::size_t i) {
    if (full() && !before(x, i, size - 1)) return;
    int slot = full() ? size - 1 : size++;
    while (slot > 0 && before(x, i, slot - 1)) {
      d[slot] = d[slot - 1];
      at[slot] = at[slot - 1];
      --slot;
    }
    d[slot] = x;
    at[slot] = i;
  }
};

KNearest::KNearest(std::vector<Coords> points) : points_(std::move(points)), axis_(points_.size(), 0) {
  build(0, points_.size());
}

void KNearest::build(std::size_t lo, std::size_t hi) {
  if (hi - lo <= kLeafSize) return;
  Coords min = points_[lo], max = points_[lo];
  for (std::size_t i = lo; i < hi; ++i)
    for (int a = 0; a < 3; ++a) {
      min[a] = std::min(min[a], points_[i][a]);
      max[a] = std::max(max[a], points_[i][a]);
    }
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (max[a] - min[a] > max[axis] - min[axis]) axis = a;
  const std::size_t mid = lo + (hi - lo) / 2;
  std::nth_element(points_.begin() + lo, points_.begin() + mid, points_.begin() + hi,
                   [axis](const Coords& p, const Coords& q) { return p[axis] < q[axis]; });
  axis_[mid] = static_cast<std::uint8_t>(axis);
  build(lo, mid);
  build(mid + 1, hi);
}

void KNearest::search(const Coords& q, std::size_t lo, std::size_t hi, Best& best) const {
  if (hi - lo <= kLeafSize) {
    for (std::size_t i = lo; i < hi; ++i) best.offer(squared_distance(q, points_[i]), i);
    return;
  }
  // The near side first, then the node, then the far side if it can hold a nearer point: the
  // nearest are found first, and fewer points are kept only to be displaced.
  const std::size_t mid = lo + (hi - lo) / 2;
  const int axis = axis_[mid];
  const double diff = q[axis] - points_[mid][axis];
  const bool left_first = diff < 0;
  search(q, left_first ? lo : mid + 1, left_first ? mid : hi, best);
  if (best.full() && diff * diff > best.worst()) return;
  best.offer(squared_distance(q, points_[mid]), mid);
  search(q, left_first ? mid + 1 : lo, left_first ? hi : mid, best);
}

double KNearest::kth_other_squared_distance(const Coords& q, int k) const {
  // q itself is in the tree at distance 0: look for k + 1 points.
  Best best(std::min<int>(k + 1, static_cast<int>(points_.size())), points_);
  search(q, 0, points_.size(), best);
  return best.worst();
}

std::vector<KNearest::Coords> KNearest::nearest(const Coords& q, int k) const {
  Best best(std::min<int>(k, static_cast<int>(points_.size())), points_);
  if (best.capacity > 0) search(q, 0, points_.size(), best);
  std::vector<Coords> found;
  found.reserve(best.size);
  for (int n = 0; n < best.size; ++n) found.push_back(points_[best.at[n]]);
  return found;
}

std::vector<double> squared_rho_of_points(const std::vector<Vec3>& points, int k) {
  // Copies of a point are adjacent in lexicographic order: the tree gets each point once.
  auto coords = [&](std::uint32_t i) { return KNearest::Coords{points[i].x, points[i].y, points[i].z}; };
  std::vector<std::uint32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return coords(a) < coords(b); });
  std::vector<KNearest::Coords> distinct;
  for (std::size_t n = 0; n < order.size(); ++n)
    if (n == 0 || coords(order[n]) != coords(order[n - 1])) distinct.push_back(coords(order[n]));
  const KNearest tree(distinct);
  std::vector<double> rho(points.size());
  for (std::size_t n = 0; n < order.size(); ++n)
    rho[order[n]] = n > 0 && coords(order[n]) == coords(order[n - 1]) ? rho[order[n - 1]]
                                                                      : tree.kth_other_squared_distance(coords(order[n]), k);
  return rho;
}

}  // namespace convect::core
