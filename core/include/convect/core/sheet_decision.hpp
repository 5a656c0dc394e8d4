#pragma once
// The sheets of one surface, decided from its thin facets and bubbles (issue 3: thin parts and
// open inputs; paper 000 section 3.2): the steps in-core reconstruction and the streaming engine
// (which decides one sheet component at a time, once complete) share, so that both give the
// same triangles.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "convect/core/thin_parts.hpp"

namespace convect::core {

struct SheetDecision {
  std::vector<bool> kept;              // per thin facet: in a kept sheet
  std::vector<std::uint32_t> sides;    // the bubble facets written into the sheets
  std::vector<IdTriangle> fillers;     // the triangles closing their small holes
  std::size_t fins = 0;                // thin facets dropped as fins of a sheet
  std::size_t rim_samples = 0;         // thin facets kept again for the rim samples they alone hold
  std::vector<IdTriangle> sheets;      // the kept facets, sides and fillers, oriented
};

/// Where the facets given are a part of a sheet whose rest is decided later (the streaming
/// engine's bounded regime, streaming/src/held_sheets.hpp): `attached(a, b)` marks the edges the
/// part shares with the rest, which count as one more triangle of the result on them (never free:
/// the rest holds them) and make the piece on them a large sheet's; `traversed` says how the
/// triangles written before from the same sheet go along an edge (orient_sheets).
struct SheetBoundary {
  EdgeTest attached;
  EdgeDirection traversed;
};

/// The convection on thin parts from the thin facets' free edges (surviving_thin_facets), the
/// sheets of at least `min_sheet` facets (keep_large_sheets) without their fins
/// (drop_sheet_fins), the bubble sides that fill their holes (bubble_sides), their holes of at
/// most `fill_holes` edges closed (hole_fillers), the facets that alone hold a sample at the rim
/// left (restore_rim_samples), all oriented (orient_sheets). `surface_on(a,
/// b)` counts the result's other triangles on an edge of a thin facet or a bubble.
SheetDecision decide_sheets(const std::vector<IdTriangle>& thin, const std::vector<IdTriangle>& bubbles,
                            const std::function<std::uint32_t(std::uint32_t, std::uint32_t)>& surface_on,
                            const std::function<Vec3(std::uint32_t)>& position, std::size_t min_sheet,
                            std::size_t fill_holes, const SheetBoundary& boundary = {});

}  // namespace convect::core
