#include "held_sheets.hpp"

namespace convect::streaming {

void HeldSheets::add_thin(const std::array<PatchVertex, 3>& vertices, const std::array<bool, 3>& announced,
                          std::uint32_t newest_arrival) {
  core::IdTriangle t;
  for (int k = 0; k < 3; ++k) {
    t[k] = static_cast<std::uint32_t>(vertices[k].id);
    Vertex& v = vertices_.try_emplace(vertices[k].id, Vertex{vertices[k].position, false}).first->second;
    v.announced = v.announced || announced[k];
  }
  thin_.push_back(t);
  arrival_.push_back(newest_arrival);
  for (int k = 0; k < 3; ++k) {
    const std::uint64_t key = core::edge_key(t[k], t[(k + 1) % 3]);
    auto [edge, fresh] = thin_edges_.emplace(key, 0);
    if (!fresh) continue;
    auto surface = surface_edges_.find(key);
    if (surface == surface_edges_.end()) continue;
    edge->second = surface->second;
    surface_edges_.erase(surface);
  }
}

void HeldSheets::add_surface(const std::array<std::uint64_t, 3>& ids) {
  for (int k = 0; k < 3; ++k) {
    const auto a = static_cast<std::uint32_t>(ids[k]), b = static_cast<std::uint32_t>(ids[(k + 1) % 3]);
    const std::uint64_t key = core::edge_key(a, b);
    auto thin = thin_edges_.find(key);
    if (thin != thin_edges_.end()) {
      ++thin->second;
      continue;
    }
    if (surface_edges_[key]++ > 0) continue;
    edges_of_[a].push_back(key);
    edges_of_[b].push_back(key);
  }
}

void HeldSheets::retired(std::uint64_t id) {
  auto edges = edges_of_.find(id);
  if (edges == edges_of_.end()) return;
  for (std::uint64_t key : edges->second) surface_edges_.erase(key);
  edges_of_.erase(edges);
}

std::uint64_t HeldSheets::finish(Patch& patch, std::size_t min_sheet, const std::function<void(std::uint32_t)>& on_kept) {
  std::vector<bool> kept = core::surviving_thin_facets(
      thin_, [&](std::uint32_t a, std::uint32_t b) { return thin_edges_.at(core::edge_key(a, b)); },
      [&](std::uint32_t id) { return vertices_.at(id).position; });
  core::keep_large_sheets(thin_, kept, min_sheet);
  std::vector<core::IdTriangle> sheets;
  for (std::size_t i = 0; i < thin_.size(); ++i) {
    if (!kept[i]) continue;
    sheets.push_back(thin_[i]);
    on_kept(arrival_[i]);
  }
  core::orient_sheets(sheets);
  std::vector<std::uint64_t> announced_now;
  for (const core::IdTriangle& t : sheets) {
    for (std::uint32_t id : t) {
      Vertex& v = vertices_.at(id);
      if (v.announced) continue;
      v.announced = true;
      announced_now.push_back(id);
      patch.new_vertices.push_back({id, v.position});
    }
    patch.triangles.push_back({t[0], t[1], t[2]});
  }
  // Every vertex is retired by now: those announced before waited here, those announced just now
  // retire at once.
  patch.retired.insert(patch.retired.end(), deferred_.begin(), deferred_.end());
  for (std::uint64_t id : announced_now) patch.retired.push_back(id);
  return sheets.size();
}

}  // namespace convect::streaming
