#pragma once
// Bubbles in open sheets (issue 3: open inputs, "boundary loops where the surface has them").
// Where the two fronts that sweep a surface with boundaries from both sides do not meet on the
// same facets, they leave a bubble between them (core/bubbles.hpp): a closed component of a few
// triangles whose equator lies on the sheet's facets around it. Dropping it, as the default
// surface drops a closed surface's bubbles, leaves a hole in the sheet (the 100k shark scan: 13
// of its 17 boundary loops, 4 to 10 edges each). Written whole, it is a closed pocket on the
// sheet. One of its two sides, cut along the sheet, continues the sheet instead. For that the
// sheet must reach the bubble: in the convection on thin parts the bubble's facets hold the edges
// they share with thin facets, as the other facets of the result do (dropped, they would free
// those edges and the sheet would open away from the bubble, widening the hole).
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "convect/core/thin_parts.hpp"

namespace convect::core {

/// Which of `bubbles` (the facets of the default surface's bubbles, as input ids) fill the holes
/// of `sheets` (the kept thin facets): their indices, increasing. A bubble here is a component of
/// those triangles joined across their edges, each edge of it on exactly two of them; its rim is
/// the set of its edges that `sheets` have. When cutting it along the rim leaves exactly two
/// parts, the one of fewer triangles fills the hole (on a tie, the one holding the smallest
/// triangle by sorted ids). The triangles chosen depend on neither the order of `bubbles` nor that
/// of `sheets`; a bubble no sheet touches along an edge gives none.
std::vector<std::uint32_t> bubble_sides(const std::vector<IdTriangle>& sheets, const std::vector<IdTriangle>& bubbles);

/// How many of `triangles` have each of their edges, by edge_key.
std::unordered_map<std::uint64_t, std::uint32_t> edge_uses(const std::vector<IdTriangle>& triangles);

}  // namespace convect::core
