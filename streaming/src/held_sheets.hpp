#pragma once
// Thin facets in the streaming engine (the default surface and `--open`): the convection on thin
// parts (core/thin_parts.hpp) needs a sheet's free edges, and its size and orientation the whole
// sheet, so the thin facets are held until the end of the stream and decided there exactly as
// in-core. Held meanwhile: the thin facets with their vertices' positions, for each of their
// edges how many surface facets have it, the edges of the surface facets whose vertices have not
// retired (a later thin facet may share them; one on a retired vertex cannot), and the
// retirement of announced vertices that held facets use. Memory: the thin sheets and the
// surface edges of the active band.
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include "convect/core/thin_parts.hpp"
#include "convect/streaming/stream_types.hpp"

namespace convect::streaming {

class HeldSheets {
 public:
  /// A thin facet, its vertices as (id, position), whether each was announced already, and the
  /// slice that brought the newest of them.
  void add_thin(const std::array<PatchVertex, 3>& vertices, const std::array<bool, 3>& announced,
                std::uint32_t newest_arrival);
  void add_surface(const std::array<std::uint64_t, 3>& ids);
  /// No later facet uses vertex `id`: its surface edges are forgotten.
  void retired(std::uint64_t id);
  /// True when a held facet uses vertex `id`.
  bool holds(std::uint64_t id) const { return vertices_.count(id) != 0; }
  /// Vertex `id`, held, was announced by a surface facet.
  void announced(std::uint64_t id) { vertices_.at(id).announced = true; }
  /// Vertex `id`, held and announced, retires: after the held facets are decided.
  void defer_retirement(std::uint64_t id) { deferred_.push_back(id); }
  /// At the end of the stream: the surviving facets, in sheets of at least `min_sheet` of them
  /// (core::drop_small_sheets), oriented, into `patch` (announcing their vertices), then the
  /// retirements held back; `kept` hears the newest arrival of each facet kept. Returns the
  /// facets kept.
  std::uint64_t finish(Patch& patch, std::size_t min_sheet, const std::function<void(std::uint32_t)>& kept);

 private:
  struct Vertex {
    core::Vec3 position;
    bool announced;
  };
  std::vector<core::IdTriangle> thin_;
  std::unordered_map<std::uint64_t, std::uint32_t> thin_edges_;    // edge of a thin facet: surface facets on it
  std::unordered_map<std::uint64_t, std::uint32_t> surface_edges_; // other surface edges, vertices not retired
  std::unordered_map<std::uint64_t, std::vector<std::uint64_t>> edges_of_;  // vertex: its surface_edges_
  std::vector<std::uint32_t> arrival_;  // of thin_
  std::unordered_map<std::uint64_t, Vertex> vertices_;
  std::vector<std::uint64_t> deferred_;
};

}  // namespace convect::streaming
