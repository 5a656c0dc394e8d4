#pragma once
// Tunnel plugs (issue 3, noise): where the sampling noise is a few sample spacings thick, the
// convection can dig a tunnel thinner than the sampling through the surface, and the two fronts
// meet inside it on a facet Gabriel from both sides: a thin facet (paper 000 section 3.2) whose
// three edges lie on the surface around the tunnel's mouth. Dropping it, as the default surface
// drops a volume's thin facets, leaves a handle the sampled surface does not have (measured: 3 of
// the 5 extra handles of a 1M triceratops scan with 0.05% noise). Written on both sides instead,
// as the pseudo-surface has it, it closes the tunnel: the manifold split pairs each side with the
// surface it faces (continuing_pairs) and cuts the tunnel's wall along the mouth.
//
// A thin facet is a plug when each of its edges has exactly two other triangles of the result,
// each of its vertices has one closed fan of them, and its three edges do not separate the
// surface: a walk across the surface's other edges leads from one side of the mouth to the other
// within kPlugSearchTriangles triangles (a tunnel thinner than the sampling is short).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "convect/core/thin_parts.hpp"

namespace convect::core {

/// How many triangles the walk from one side of a mouth to the other visits at most.
inline constexpr std::size_t kPlugSearchTriangles = 400;

/// The indices of the thin facets (`thin`, those with kept[i] false) that plug a tunnel of the
/// result's other triangles: `surface` and the kept thin facets. `on_thin_edges` counts the
/// surface triangles on every edge of `thin` (surface_on_edges). Taken one at a time in the order
/// of their sorted vertex ids, none sharing a vertex with an earlier plug.
std::vector<std::uint32_t> tunnel_plugs(const std::vector<IdTriangle>& thin, const std::vector<bool>& kept,
                                        const std::vector<IdTriangle>& surface,
                                        const SurfaceOnEdges& on_thin_edges);

}  // namespace convect::core
