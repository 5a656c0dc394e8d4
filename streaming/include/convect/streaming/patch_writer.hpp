#pragma once
// Patches into a mesh file as they arrive (paper 001 section 3.2), holding only the open
// vertices: announced and not yet retired.
//
// Plain: vertices are numbered in announcement order and triangles written as they come.
// Split (the default mode's manifold output, issue 3): a vertex is written once per fan when it
// retires, exactly as core::split_non_manifold would split the whole mesh (all the triangles of
// a vertex, and so of its edges, have arrived by then), and a triangle is written once its three
// vertices have retired. Each fan vertex gets the normal of its fan (core/surface_normals.hpp).
// The rules that need more than one vertex's triangles wait for them: a pinched edge for its
// other end, a tangled edge for its other end and the far ends of the shared edges at both.
// Smoothing (core/surface_smoothing.hpp, split mode): a vertex is written at the position the
// in-core smoothing gives it, once that is known for it and its neighbours (their targets, their
// fans and their neighbours' first-pass answers); the split and the rules above still read the
// samples' positions, as in-core.
#include <array>
#include <limits>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "convect/core/mesh_io.hpp"
#include "convect/core/mesh_stream_writer.hpp"
#include "convect/streaming/stream_types.hpp"

namespace convect::streaming {

class SampleWindow;

class PatchWriter {
 public:
  /// Throws core::OutputError when the temporary files beside `path` cannot be created.
  /// Split mode writes per-vertex normals too (core::fan_normal of each fan, as the in-core
  /// default mode does).
  PatchWriter(const std::string& path, core::MeshFormat format, bool split = false);
  ~PatchWriter();

  /// Split mode: writes the vertices smoothed, each onto the plane of its k nearest samples
  /// within `radius` (core/surface_smoothing.hpp). Every sample then comes through
  /// take_samples(), and every patch carries its announce_floor (StreamOptions::announce_floor).
  void smooth(Axis axis, int k, double radius);
  /// Smoothing: a slice's samples, before the patch the engine gave for that slice.
  void take_samples(const std::vector<core::Vec3>& points, double next_lower_bound);

  /// Throws core::InvalidInput for a triangle on a vertex never announced or already retired, or
  /// a vertex announced twice (a patch stream that breaks its own rules, e.g. from a peer).
  void take(const Patch& p);
  /// Writes the final file. Throws core::InvalidInput when announced vertices were never retired
  /// in split mode (their triangles cannot be written).
  void finish();

  std::uint64_t patches() const { return patches_; }
  /// The most vertices announced and not yet written at once (split mode: a retired vertex of a
  /// pinched edge waits for the edge's other end).
  std::uint64_t max_open_vertices() const { return max_open_; }
  std::uint64_t triangles() const { return writer_.triangles(); }
  /// Split mode: vertex copies made for second and later fans.
  std::uint64_t added_vertices() const { return added_vertices_; }
  /// Split mode: edges paired another way to untangle them (core::split_non_manifold).
  std::uint64_t untangled_edges() const { return untangled_edges_; }
  /// Sheets written in parts that finish() turned (Patch::turned_sheets). A sheet that shares a
  /// fan with other triangles stays as it was written: turned alone, the fan would face two ways.
  std::uint64_t turned_sheets() const { return turned_count_; }
  /// Smoothing: vertices written at their targets, and left where they were (core::SmoothingCounts).
  std::uint64_t smoothed_vertices() const { return smoothed_; }
  std::uint64_t smoothing_held() const { return smoothing_held_; }
  /// Smoothing: the most samples held at once.
  std::uint64_t max_samples() const { return max_samples_; }

 private:
  /// A vertex that an open vertex or a waiting triangle still names (split mode): its id and its
  /// sample position, which the split's geometry reads until its last triangle is written.
  struct Corner {
    std::uint64_t id;
    core::Vec3 position;
    std::uint32_t users;  // the waiting triangles on it, and its open vertex while open
  };
  /// A triangle waiting for its vertices' fans (split mode).
  struct Waiting {
    std::array<std::uint32_t, 3> corner;  // in corners_
    std::array<std::uint32_t, 3> out;     // output vertex of each corner, once its vertex retired
    std::uint32_t sheet;                  // Patch::triangle_sheets
  };
  /// A group of an edge's triangles (slots, ascending) that are all of one fan at this end.
  struct Candidate {
    std::uint64_t other;  // the edge's other end
    std::vector<std::uint32_t> slots;
  };
  /// Pairs of an edge's triangles (slots) that continue each other, by the edge's other end.
  using SlotPairs = std::pair<std::uint64_t, std::vector<std::pair<std::uint32_t, std::uint32_t>>>;
  /// What few open vertices need: the rules that wait for other vertices, and the smoothing.
  struct Links {
    std::vector<Candidate> candidates;  // those whose other end has not retired yet
    std::size_t unanswered = 0;         // the distinct other ends among them
    /// The pinched groups (slots, ascending) of its edges, by other end.
    std::vector<std::pair<std::uint64_t, std::vector<std::uint32_t>>> pinched;
    /// The other ends of its edges that may be tangled (some fan here holds three or more of
    /// their triangles), not decided yet.
    std::vector<std::uint64_t> knots;
    /// The pairs of its untangled edges, which replace the rules' pairs there.
    std::vector<SlotPairs> untangled;
    /// Smoothing: its target once known, the first pass's answer once known (retired, its
    /// neighbours' targets known), and whether it is placed (its output position known).
    std::optional<core::Vec3> target;
    std::optional<bool> first_pass;
    bool placed = false;
  };
  /// An announced vertex not written yet; small, as the band holds many (the links apart).
  struct Open {
    std::uint32_t corner = 0;  // in corners_
    /// Retired, its fans not written yet: it waits for the other ends of its candidate edges.
    bool retired = false;
    std::vector<std::uint32_t> star;  // slots in waiting_ of its triangles
    std::unique_ptr<Links> links;     // made on first need
    Links& more() {
      if (!links) links = std::make_unique<Links>();
      return *links;
    }
    const Links& about() const {
      static const Links none;
      return links ? *links : none;
    }
  };
  /// What fans() also finds or assumes.
  struct FanQuery {
    std::vector<Candidate>* candidates = nullptr;  // pinch candidates at this end
    std::vector<std::uint64_t>* knots = nullptr;   // other ends of edges that may be tangled
    const SlotPairs* trial = nullptr;              // pairs to assume for one edge
  };
  void take_triangle(const std::array<std::uint64_t, 3>& t, std::uint32_t sheet, const std::string& where);
  void retire(std::uint64_t id);
  /// Which corner of triangle `slot` vertex `id` is.
  int corner_of(std::uint64_t id, std::uint32_t slot) const;
  /// The ids and the sample positions of triangle `slot`'s corners.
  std::array<std::uint64_t, 3> ids(std::uint32_t slot) const;
  const core::Vec3& position(std::uint32_t slot, int k) const { return corners_[waiting_[slot].corner[k]].position; }
  const core::Vec3& position(const Open& v) const { return corners_[v.corner].position; }
  /// A new corner (users 1: its open vertex), and one user fewer (the corner freed at none).
  std::uint32_t add_corner(std::uint64_t id, const core::Vec3& position);
  void release_corner(std::uint32_t c);
  /// The fan of each triangle of v's star (an index into it), as core::split_non_manifold joins
  /// them, v's pinched groups included; lists in `candidates` the groups core::pinch_candidates
  /// finds at this end. Candidates are asked for when v retires, before any group of its edges
  /// is pinched (that needs both ends retired), so they come from the plain pairs as in-core.
  std::vector<std::uint32_t> fans(std::uint64_t id, const Open& v, const FanQuery& query) const;
  std::vector<std::uint32_t> fans(std::uint64_t id, const Open& v) const;
  /// Decides every knot it can (its ends and the far ends of the shared edges at them retired,
  /// their pinches decided) and writes the retired vertices left with nothing to wait for.
  void settle();
  /// Decides knot (a, b) as core::split_non_manifold does; false while something it needs to
  /// know has not retired.
  bool untangle(std::uint64_t a, std::uint64_t b);
  /// Smoothing: takes every step the samples and retirements so far allow (targets, first
  /// passes, placements), forgetting the samples no vertex to come can reach.
  void place_vertices();
  /// Smoothing: vertex `id` and the other corners of its triangles are placed.
  bool ready(std::uint64_t id, const Open& v) const;
  /// The other corners of v's triangles, each once.
  std::vector<std::uint64_t> neighbours(std::uint64_t id, const Open& v) const;
  /// Writes vertex id once per fan (`fan`, from fans()) and the triangles this completes.
  void write_fans(std::uint64_t id, const std::vector<std::uint32_t>& fan);

  core::MeshStreamWriter writer_;
  bool split_;
  std::unordered_map<std::uint64_t, std::uint32_t> index_;  // plain: id -> output vertex
  std::unordered_map<std::uint64_t, Open> open_;            // split
  std::vector<Corner> corners_;
  std::vector<std::uint32_t> free_corners_;
  std::vector<Waiting> waiting_;
  std::vector<std::uint32_t> free_slots_;
  std::vector<std::uint64_t> unsettled_;  // retired, not written: waiting for pinches or knots
  std::uint64_t patches_ = 0, max_open_ = 0, added_vertices_ = 0, untangled_edges_ = 0, turned_count_ = 0;
  std::unordered_set<std::uint32_t> turned_, pinned_;  // sheets to turn; sheets in a fan with others
  std::unique_ptr<SampleWindow> window_;  // smoothing
  /// Smoothing: by slot of waiting_, where the triangle's corners are written (moved once placed).
  std::vector<std::array<core::Vec3, 3>> output_;
  /// Where the corners of waiting triangle `slot` are written.
  std::array<core::Vec3, 3> output(std::uint32_t slot) const {
    return window_ ? output_[slot] : std::array<core::Vec3, 3>{position(slot, 0), position(slot, 1), position(slot, 2)};
  }
  double floor_ = -std::numeric_limits<double>::infinity();  // the last patch's announce_floor
  Axis axis_ = Axis::x;
  std::uint64_t smoothed_ = 0, smoothing_held_ = 0, max_samples_ = 0;
};

}  // namespace convect::streaming
