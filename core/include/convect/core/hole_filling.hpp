#pragma once
// Small holes in sheets (issue 3: open inputs, "boundary loops where the surface has them").
// With noise, the facets of an open sheet can open from both sides where the samples scatter
// across it (a facet's diametral ball holds a sample of the other side): the raw convection
// result itself has holes there, a few sample spacings wide (a 100k shark scan with 0.05% noise:
// 1,883 loops of 3 to 21 edges besides the model's own 4 of 220 to 450). A loop of at most
// `max_edges` edges is closed by the triangulation of its polygon of least total area (no new
// vertex: the output's vertices are samples), an open input's holes being that much larger.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "convect/core/thin_parts.hpp"

namespace convect::core {

/// The default largest hole filled, in edges (`--fill-holes`, README "Open surfaces").
inline constexpr std::size_t kDefaultFilledHoleEdges = 24;

/// The triangles that close the small holes of `sheets` (kept thin facets, bubble sides included).
/// Free edges are those of one sheet triangle that `others_on(a, b)`, the count of the result's
/// other triangles on them, says no other triangle has. The free edges join into pieces: at a
/// vertex on two of them the two continue each other; where two holes, or a hole and the rim,
/// touch at a vertex (two fans of sheet triangles around it, each ending on two free edges), each
/// fan's edge into the vertex continues the other fan's edge out of it, as the sheet is oriented,
/// which splits the touching loops apart; a piece going through any other vertex stops there. A
/// hole is a piece that closes through distinct vertices while the sheet it bounds (its
/// component, joined across edges) has a longer piece, its outer rim: a sheet's rim is never
/// closed, and neither loop of an annulus. One of 3 to `max_edges` edges is triangulated as a
/// polygon, of least total area, without a diagonal that is an edge of its sheet or of a hole
/// filled before it (none possible: left open). Each component is taken apart: a vertex two of
/// them share counts in each. The polygon starts at its smallest id toward the smaller of its two
/// neighbours and ties go to the first split, so the result depends on neither the order nor the
/// orientation of `sheets`; the triangles' orientation is left to orient_sheets. `continues(a,
/// b)`, when given, marks edges where the sheet goes on beyond `sheets` (a part decided before
/// its rest, sheet_decision.hpp): a component with one has its outer rim there, longer than any hole.
std::vector<IdTriangle> hole_fillers(const std::vector<IdTriangle>& sheets,
                                     const std::function<std::uint32_t(std::uint32_t, std::uint32_t)>& others_on,
                                     const std::function<Vec3(std::uint32_t)>& position, std::size_t max_edges,
                                     const EdgeTest& continues = {});

}  // namespace convect::core
