#include "convect/streaming/patch_writer.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

#include "convect/core/error.hpp"
#include "convect/core/manifold_split.hpp"
#include "convect/core/surface_normals.hpp"

namespace convect::streaming {
namespace {

constexpr std::uint32_t kUnset = std::numeric_limits<std::uint32_t>::max();

}  // namespace

void PatchWriter::take(const Patch& p) {
  ++patches_;
  const std::string where = "patch " + std::to_string(patches_) + ": ";
  for (const PatchVertex& v : p.new_vertices) {
    const bool fresh = split_ ? open_.emplace(v.id, Open{v.position, {}}).second
                              : index_.emplace(v.id, writer_.add_vertex(v.position)).second;
    if (!fresh) throw core::InvalidInput(where + "vertex " + std::to_string(v.id) + " announced twice");
  }
  for (const auto& t : p.triangles) take_triangle(t, where);
  max_open_ = std::max<std::uint64_t>(max_open_, split_ ? open_.size() : index_.size());
  for (std::uint64_t id : p.retired) {
    if (split_) {
      retire(id);
    } else {
      index_.erase(id);
    }
  }
}

void PatchWriter::take_triangle(const std::array<std::uint64_t, 3>& t, const std::string& where) {
  auto missing = [&](std::uint64_t id) {
    return core::InvalidInput(where + "triangle on vertex " + std::to_string(id) + ", not announced or retired");
  };
  if (!split_) {
    core::Triangle tri;
    for (int k = 0; k < 3; ++k) {
      auto it = index_.find(t[k]);
      if (it == index_.end()) throw missing(t[k]);
      tri[k] = it->second;
    }
    writer_.add_triangle(tri);
    return;
  }
  Waiting w{t, {}, {kUnset, kUnset, kUnset}};
  std::array<Open*, 3> ends{};
  for (int k = 0; k < 3; ++k) {
    auto it = open_.find(t[k]);
    if (it == open_.end()) throw missing(t[k]);
    ends[k] = &it->second;
    w.positions[k] = it->second.position;
  }
  std::uint32_t slot;
  if (free_slots_.empty()) {
    slot = static_cast<std::uint32_t>(waiting_.size());
    waiting_.push_back(w);
  } else {
    slot = free_slots_.back();
    free_slots_.pop_back();
    waiting_[slot] = w;
  }
  for (Open* o : ends) o->star.push_back(slot);
}

void PatchWriter::retire(std::uint64_t id) {
  auto it = open_.find(id);
  if (it == open_.end()) return;
  const Open& v = it->second;
  const std::vector<std::uint32_t>& star = v.star;
  auto corner = [&](std::uint32_t slot) {
    const auto& ids = waiting_[slot].ids;
    return ids[0] == id ? 0 : ids[1] == id ? 1 : 2;
  };
  // The fans of `id`: its triangles joined across its edges by core::continuing_pairs.
  std::vector<std::uint32_t> parent(star.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  struct Use {
    std::uint64_t other;
    std::uint32_t local;
    bool forward;  // the triangle traverses id -> other
    core::Vec3 other_position, apex;
  };
  std::vector<Use> uses;
  for (std::uint32_t i = 0; i < star.size(); ++i) {
    const Waiting& w = waiting_[star[i]];
    const int k = corner(star[i]);
    const int next = (k + 1) % 3, prev = (k + 2) % 3;
    uses.push_back({w.ids[next], i, true, w.positions[next], w.positions[prev]});
    uses.push_back({w.ids[prev], i, false, w.positions[prev], w.positions[next]});
  }
  std::sort(uses.begin(), uses.end(), [](const Use& a, const Use& b) { return a.other < b.other; });
  std::vector<core::EdgeTriangle> around;
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    while (j < uses.size() && uses[j].other == uses[i].other) ++j;
    around.clear();
    for (std::size_t k = i; k < j; ++k) around.push_back({uses[k].forward, uses[k].apex});
    for (const auto& [x, y] : core::continuing_pairs(v.position, uses[i].other_position, around))
      parent[find(uses[i + x].local)] = find(uses[i + y].local);
    i = j;
  }
  std::vector<std::vector<std::array<core::Vec3, 3>>> fans(star.size());
  for (std::uint32_t i = 0; i < star.size(); ++i) fans[find(i)].push_back(waiting_[star[i]].positions);
  std::vector<std::uint32_t> fan_vertex(star.size(), kUnset);
  bool first = true;
  for (std::uint32_t i = 0; i < star.size(); ++i) {
    std::uint32_t& out = fan_vertex[find(i)];
    if (out == kUnset) {
      const core::Vec3 normal = core::fan_normal(fans[find(i)]);
      out = writer_.add_vertex(v.position, &normal);
      added_vertices_ += !first;
      first = false;
    }
    Waiting& w = waiting_[star[i]];
    w.out[corner(star[i])] = out;
    if (std::find(w.out.begin(), w.out.end(), kUnset) == w.out.end()) {
      writer_.add_triangle({w.out[0], w.out[1], w.out[2]});
      free_slots_.push_back(star[i]);
    }
  }
  open_.erase(it);
}

void PatchWriter::finish() {
  if (!open_.empty())
    throw core::InvalidInput(std::to_string(open_.size()) + " vertices were announced and never retired");
  writer_.finish();
}

}  // namespace convect::streaming
