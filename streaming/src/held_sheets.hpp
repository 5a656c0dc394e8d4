#pragma once
// Thin facets in the streaming engine (the default surface and `--open`): the convection on thin
// parts (core/thin_parts.hpp) needs a sheet's free edges, and its size and orientation the whole
// sheet, so the thin facets are held until their sheet is complete and decided then exactly as
// in-core. A sheet here is a component of thin facets joined across their edges; it is complete
// once every vertex of it has retired (a later thin facet would share an edge with it, whose
// vertices cannot have retired), and every step in-core (opening from free edges, the size rule,
// orientation) stays inside such a component, so deciding it alone gives the in-core answer.
// Held meanwhile: the incomplete sheets with their vertices' positions, for each of their edges
// how many surface facets have it, the edges of the surface facets whose vertices have not
// retired (a later thin facet may share them; one on a retired vertex cannot), and the
// retirement of announced vertices that held facets use. The facets of bubbles are held the same
// way (a bubble touching a sheet joins its component), since a side of one may fill a sheet's
// hole (core/bubble_sides.hpp). Memory: the open sheets and the surface edges of the active band.
//
// The bounded regime cannot hold a sheet that only ends with the stream (a terrain, any open
// scan: the whole surface is one sheet) and decides it in parts (take_settled): the sheet is
// decided as it stands, every edge a later facet may still join (a vertex not retired) held as if
// one more triangle had it, and the facets on retired vertices a few facets away from the others
// are written (but small holes and bubbles reaching the rest, which wait whole); the rest then
// counts the written triangles as surface on the edges it shares with them and orients itself
// along them. The sheet's triangles are marked in the patches, and once it is complete the last
// patch turns them all if the whole faces the other way than in-core (Patch::turned_sheets). A
// forced decision: once the rest is complete, the convection on thin parts might have reached a
// written facet through it.
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include "convect/core/thin_parts.hpp"
#include "flat_map.hpp"
#include "convect/streaming/stream_types.hpp"

namespace convect::streaming {

class HeldSheets {
 public:
  /// A thin facet, its vertices as (id, position), whether each was announced already, and the
  /// slice that brought the newest of them.
  void add_thin(const std::array<PatchVertex, 3>& vertices, const std::array<bool, 3>& announced,
                std::uint32_t newest_arrival) {
    add(vertices, announced, newest_arrival, false);
  }
  /// The same for a facet of a bubble (core/bubbles.hpp), held with the sheets it may touch: a
  /// side of it fills their hole (core/bubble_sides.hpp), the rest is dropped.
  void add_bubble(const std::array<PatchVertex, 3>& vertices, const std::array<bool, 3>& announced,
                  std::uint32_t newest_arrival) {
    add(vertices, announced, newest_arrival, true);
  }
  void add_surface(const std::array<std::uint64_t, 3>& ids);
  /// True when a held facet uses vertex `id`.
  bool holds(std::uint64_t id) const { return vertices_.count(id) != 0; }
  /// The least coordinate along `axis` of the held vertices not announced yet (infinity when none).
  double lowest_unannounced(Axis axis) const;
  /// Vertex `id`, held, was announced by a surface facet.
  void announced(std::uint64_t id) { vertices_.at(id).announced = true; }
  /// No later facet uses vertex `id`: its surface edges are forgotten, and the sheets it
  /// completes are decided by the next take_complete(). While held facets use it, its retirement
  /// is sent by take_complete(), after them (when it was announced).
  void retired(std::uint64_t id);
  /// The sheets complete so far (all of them at the end of the stream): their surviving facets,
  /// in sheets of at least `min_sheet` of them (core::keep_large_sheets), oriented, into `patch`
  /// (announcing their vertices) with their holes of at most `fill_holes` edges filled, then the
  /// retirements held back for them; `kept` hears the
  /// newest arrival of each facet kept. Returns the thin facets kept; bubble_sides() counts the
  /// bubble facets written.
  std::uint64_t take_complete(Patch& patch, std::size_t min_sheet, std::size_t fill_holes, bool all,
                              const std::function<void(std::uint32_t)>& kept);
  /// The bounded regime's forced rule: a sheet not complete with at least `least` facets whose
  /// vertices have all retired is decided as it stands, as take_complete() decides a sheet, the
  /// edges a later facet may join held, and those facets, kSettledMargin rings away from the
  /// others, written; one sheet at a time (the first such, then the sheet it grows into), others
  /// waiting to join it or to be complete. Returns the thin facets kept.
  std::uint64_t take_settled(Patch& patch, std::size_t min_sheet, std::size_t fill_holes, std::size_t least,
                             const std::function<void(std::uint32_t)>& kept);
  /// Facets decided by take_settled() so far (kept or not), and in how many parts.
  std::uint64_t settled_facets() const { return settled_facets_; }
  std::uint64_t settled_parts() const { return settled_parts_; }
  std::uint64_t bubble_sides() const { return bubble_sides_; }
  /// Kept thin facets dropped as fins (core::drop_sheet_fins), so far.
  std::uint64_t sheet_fins() const { return sheet_fins_; }
  /// Thin facets kept again for the rim samples they alone hold (core::restore_rim_samples), so far.
  std::uint64_t rim_samples() const { return rim_samples_; }
  /// Triangles closing small holes of the kept sheets (core/hole_filling.hpp), written so far.
  std::uint64_t hole_fillers() const { return hole_fillers_; }

 private:
  /// take_settled() writes a facet on retired vertices only this many facets (rings of shared
  /// vertices) away from any facet on a vertex not retired: in-core, the convection on thin parts
  /// reaches it from there only through that many facets (measured on two 1,500-point patches in
  /// 20 slices, facets differing from in-core: 18 at 0 rings, 16 at 2, 8 at 4, 5 at 8).
  static constexpr int kSettledMargin = 4;
  struct Vertex {
    core::Vec3 position;
    bool announced = false;
    bool retired = false;
    std::vector<std::uint32_t> facets;  // slots of the held facets on it
  };
  struct Facet {
    core::IdTriangle ids;
    std::uint32_t arrival;
    bool bubble;
    std::uint8_t unretired = 3;  // corners not retired yet
  };
  void add(const std::array<PatchVertex, 3>& vertices, const std::array<bool, 3>& announced,
           std::uint32_t newest_arrival, bool bubble);
  std::uint32_t root(std::uint32_t slot);
  /// Purges surface_edges_ of the edges on retired vertices, when they may be many.
  void forget_retired_surface_edges();
  /// Decides the facets in `slots`, a whole sheet; `as_it_stands` (take_settled()): those on
  /// retired vertices only, the sheet's other facets as they stand holding the edges a later facet
  /// may join. Returns the facets left (their slots).
  /// Written triangles are marked as of `sheet` (Patch::triangle_sheets; 0: none).
  std::vector<std::uint32_t> decide(const std::vector<std::uint32_t>& slots, bool as_it_stands, Patch& patch,
                                    std::size_t min_sheet, std::size_t fill_holes,
                                    const std::function<void(std::uint32_t)>& kept, std::uint64_t& kept_count,
                                    std::uint32_t sheet);

  std::vector<Facet> facets_;        // by slot; a decided sheet's slots are reused
  std::vector<std::uint32_t> parent_;  // union-find over slots
  /// At a root: the sheet's slots, and how many of its facets' corners have not retired.
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> members_;
  std::unordered_map<std::uint32_t, std::uint32_t> open_corners_;
  std::vector<std::uint32_t> free_slots_, complete_;  // complete_: roots of complete sheets
  /// An edge of a held facet: a slot of a held facet on it (kNone once that part is written and
  /// the edge stays for the rest), and how many surface facets have it.
  struct HeldEdge {
    std::uint32_t first = kNone;
    std::uint32_t surface = 0;
  };
  FlatMap<HeldEdge> held_edges_;
  /// Other surface edges: those of vertices not retired, and some of retired ones not forgotten yet.
  FlatMap<std::uint32_t> surface_edges_;
  std::size_t surface_edges_kept_ = 0;               // by the last purge
  std::vector<std::uint32_t> retired_since_purge_;   // vertices
  std::unordered_map<std::uint64_t, Vertex> vertices_;
  /// Edges a part decided by take_settled() shares with the rest: how its triangle goes along
  /// each (from, to), for the rest's orientation; (kNone, kNone) where two go both ways.
  std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>> written_along_;
  /// The root of the sheet take_settled() writes in parts (kNone: none yet, or it completed).
  static constexpr std::uint32_t kNone = ~std::uint32_t{0};
  std::uint32_t writing_ = kNone;
  /// Its mark in the patches (Patch::triangle_sheets), the marks made so far, and its triangles
  /// written so far, as written.
  std::uint32_t sheet_tag_ = 0, sheet_tags_ = 0;
  core::SheetMeasure written_;
  std::uint64_t settled_facets_ = 0;
  std::uint64_t settled_parts_ = 0;
  std::uint64_t bubble_sides_ = 0;
  std::uint64_t sheet_fins_ = 0;
  std::uint64_t rim_samples_ = 0;
  std::uint64_t hole_fillers_ = 0;
};

}  // namespace convect::streaming
