#pragma once
// Whether points span three dimensions (a triangulation of them has dimension 3), taken one at a
// time: a first point, a second apart from it, a third off their line, a fourth off their plane.
#include <vector>

#include "convect/core/delaunay.hpp"

namespace convect::core {

class AffineSpan {
 public:
  /// Takes p; true once four affinely independent points have been taken.
  bool add(const Point& p) {
    if (found_.size() == 4) return true;
    const bool independent = found_.empty()       ? true
                             : found_.size() == 1 ? p != found_[0]
                             : found_.size() == 2 ? !CGAL::collinear(found_[0], found_[1], p)
                                                  : !CGAL::coplanar(found_[0], found_[1], found_[2], p);
    if (independent) found_.push_back(p);
    return found_.size() == 4;
  }

 private:
  std::vector<Point> found_;
};

}  // namespace convect::core
