#pragma once
// The streaming engine: slices in, certain surface patches out (paper 001 section 3.2 over the
// convection of paper 000). In the exact regime (max_lag 0) the union of the patches equals the
// in-core reconstruction (convect::core::reconstruct) triangle for triangle, for every slicing; in
// the bounded regime decisions that wait too long are forced by refinement with scaffolding
// points, and the result may differ from in-core where they were.
#include <memory>
#include <vector>

#include "convect/streaming/stream_types.hpp"

namespace convect::streaming {

class StreamEngine {
 public:
  /// Opens a stream. Throws core::InvalidInput for an empty or non-finite box or bad parameters.
  explicit StreamEngine(const StreamOptions& options);
  ~StreamEngine();
  StreamEngine(const StreamEngine&) = delete;
  StreamEngine& operator=(const StreamEngine&) = delete;

  /// Adds a slice: `points` in any order, and the promise that no later point has a sweep
  /// coordinate below `next_lower_bound`. Throws SliceError, naming the point, for a point that is
  /// not finite, lies outside the box or below the previous promise, and for a bound that is not
  /// finite or lower than the previous one; the stream is then unchanged. Empty slices are legal.
  /// Returns the triangles that became certain. A point's id is its index in the stream, or
  /// ids[i] when `ids` is given (distinct ids below 2^32 - 1, e.g. positions in a file that was
  /// sorted before streaming, so that the result equals the in-core one on that file). An id
  /// repeated inside the slice, or the reserved 2^32 - 1, is refused; an id repeated across
  /// slices is not detected (that would take memory in the stream's length) and breaks the
  /// patch rules for that vertex.
  Patch add_slice(const std::vector<core::Vec3>& points, double next_lower_bound,
                  const std::vector<std::uint32_t>* ids = nullptr);

  /// Ends the stream: every remaining triangle is emitted and every announced vertex retired.
  /// Throws core::InvalidInput when the points never spanned three dimensions. No slice may
  /// follow.
  Patch finish();

  StreamStats stats() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace convect::streaming
