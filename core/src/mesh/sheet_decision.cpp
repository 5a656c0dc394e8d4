#include "convect/core/sheet_decision.hpp"

#include <unordered_map>

#include "convect/core/bubble_sides.hpp"
#include "convect/core/hole_filling.hpp"

namespace convect::core {

SheetDecision decide_sheets(const std::vector<IdTriangle>& thin, const std::vector<IdTriangle>& bubbles,
                            const std::function<std::uint32_t(std::uint32_t, std::uint32_t)>& on_surface,
                            const std::function<Vec3(std::uint32_t)>& position, std::size_t min_sheet,
                            std::size_t fill_holes, const SheetBoundary& boundary) {
  SheetDecision d;
  // The rest of a sheet decided later holds the edges it shares with these facets.
  const auto surface_on = [&](std::uint32_t a, std::uint32_t b) {
    return on_surface(a, b) + (boundary.attached && boundary.attached(a, b) ? 1u : 0u);
  };
  {  // the thin facets' edges, numbered once for the steps on them (freed before the next steps')
    const TriangleEdges edges(thin);
    const PerEdge others = count_on_edges(edges, surface_on);
    // A bubble's facets hold the edges they share with thin facets (bubble_sides.hpp).
    const std::unordered_map<std::uint64_t, std::uint32_t> on_bubbles = edge_uses(bubbles);
    PerEdge holding(others);
    for (std::uint32_t e = 0; e < edges.size(); ++e) {
      const auto on = on_bubbles.find(edges.key(e));
      if (on != on_bubbles.end()) holding[e] += on->second;
    }
    d.kept = surviving_thin_facets(thin, edges, holding, position);
    keep_large_sheets(thin, edges, d.kept, min_sheet, boundary.attached);
    d.fins = drop_sheet_fins(thin, edges, d.kept, others, min_sheet, boundary.attached);
  }
  for (std::size_t i = 0; i < thin.size(); ++i)
    if (d.kept[i]) d.sheets.push_back(thin[i]);
  const std::size_t kept_facets = d.sheets.size();
  d.sides = bubble_sides(d.sheets, bubbles);
  for (std::uint32_t i : d.sides) d.sheets.push_back(bubbles[i]);
  d.fillers = hole_fillers(d.sheets, surface_on, position, fill_holes, boundary.attached);
  d.sheets.insert(d.sheets.end(), d.fillers.begin(), d.fillers.end());
  // The rim once the holes are closed: a facet of a hole's inside is not a rim's.
  const std::vector<IdTriangle> also(d.sheets.begin() + kept_facets, d.sheets.end());  // sides, fillers
  const std::vector<bool> before = d.kept;
  d.rim_samples = restore_rim_samples(thin, d.kept, also, surface_on);
  for (std::size_t i = 0; i < thin.size(); ++i)
    if (d.kept[i] && !before[i]) d.sheets.push_back(thin[i]);
  orient_sheets(d.sheets, position, boundary.traversed);
  return d;
}

}  // namespace convect::core
