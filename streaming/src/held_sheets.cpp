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
}

void HeldSheets::add_surface(const std::array<std::uint64_t, 3>& ids) {
  surface_.push_back({static_cast<std::uint32_t>(ids[0]), static_cast<std::uint32_t>(ids[1]),
                      static_cast<std::uint32_t>(ids[2])});
}

std::uint64_t HeldSheets::finish(Patch& patch, const std::function<void(std::uint32_t)>& on_kept) {
  const std::vector<bool> kept =
      core::surviving_thin_facets(thin_, surface_, [&](std::uint32_t id) { return vertices_.at(id).position; });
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
