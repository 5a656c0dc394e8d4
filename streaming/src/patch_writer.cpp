#include "convect/streaming/patch_writer.hpp"

#include <algorithm>

#include "convect/core/error.hpp"

namespace convect::streaming {

void PatchWriter::take(const Patch& p) {
  ++patches_;
  const std::string where = "patch " + std::to_string(patches_) + ": ";
  for (const PatchVertex& v : p.new_vertices)
    if (!index_.emplace(v.id, writer_.add_vertex(v.position)).second)
      throw core::InvalidInput(where + "vertex " + std::to_string(v.id) + " announced twice");
  for (const auto& t : p.triangles) {
    core::Triangle tri;
    for (int k = 0; k < 3; ++k) {
      auto it = index_.find(t[k]);
      if (it == index_.end())
        throw core::InvalidInput(where + "triangle on vertex " + std::to_string(t[k]) + ", not announced or retired");
      tri[k] = it->second;
    }
    writer_.add_triangle(tri);
  }
  max_open_ = std::max<std::uint64_t>(max_open_, index_.size());
  for (std::uint64_t id : p.retired) index_.erase(id);
}

}  // namespace convect::streaming
