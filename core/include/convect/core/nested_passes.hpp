#pragma once
// Nested components (paper 000, end of section 3.5): SHRINK reaches only the part of the object
// its enclosing surface can reach, so two concentric sampled spheres give the outer one alone;
// "it is possible to repeat the shrinking process with the set of unreached points, and so on".
//
// A point is reached when a swept cell has it as a vertex. Besides the samples of surfaces
// nested inside, a pass leaves unreached the stray samples just below its surface (noise): their
// nearest neighbours are samples of that surface, reached. So a nested pass takes the unreached
// points most of whose k nearest neighbours (k of rho) are unreached too, triangulates them alone
// and runs SHRINK on them. A surface found by an odd-numbered nested pass bounds a cavity of the
// solid around it: its triangles face into the cavity.
#include <cstdint>
#include <utility>
#include <vector>

#include "convect/core/convection.hpp"

namespace convect::core {

/// At most this many nested passes (each is a Delaunay construction and a SHRINK).
constexpr std::uint64_t kMaxNestedPasses = 16;

/// The sample points of `dt` that no swept cell of `convection` has as a vertex and most of
/// whose k nearest other samples are unreached too, with their vertex data (rho reset).
std::vector<std::pair<Point, VertexInfo>> nested_points(const Delaunay& dt, const Convection& convection, int k);

}  // namespace convect::core
