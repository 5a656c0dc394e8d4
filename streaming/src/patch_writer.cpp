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
    const bool fresh = split_ ? open_.emplace(v.id, Open{v.position, {}, false, {}, 0}).second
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

std::vector<std::uint32_t> PatchWriter::fans(std::uint64_t id, const Open& v,
                                             std::vector<std::uint64_t>* candidates) const {
  const std::vector<std::uint32_t>& star = v.star;
  auto corner = [&](std::uint32_t slot) {
    const auto& ids = waiting_[slot].ids;
    return ids[0] == id ? 0 : ids[1] == id ? 1 : 2;
  };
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
  // The edges of three or four triangles, with their pairs, for the candidates.
  struct Shared {
    std::size_t first;
    std::vector<core::EdgeTriangle> around;
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
  };
  std::vector<Shared> shared;
  std::vector<core::EdgeTriangle> around;
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    while (j < uses.size() && uses[j].other == uses[i].other) ++j;
    around.clear();
    for (std::size_t k = i; k < j; ++k) around.push_back({uses[k].forward, uses[k].apex});
    auto pairs = core::continuing_pairs(v.position, uses[i].other_position, around);
    if (pinched_.count(std::minmax(id, uses[i].other))) pairs = core::pinch_pairs(around, pairs);
    for (const auto& [x, y] : pairs) parent[find(uses[i + x].local)] = find(uses[i + y].local);
    if (candidates && (j - i == 3 || j - i == 4)) shared.push_back({i, around, std::move(pairs)});
    i = j;
  }
  for (const Shared& e : shared) {
    bool one_fan = true;
    for (std::size_t k = 1; k < e.around.size(); ++k)
      one_fan = one_fan && find(uses[e.first + k].local) == find(uses[e.first].local);
    if (one_fan && core::pinch_pairs(e.around, e.pairs) != e.pairs) candidates->push_back(uses[e.first].other);
  }
  std::vector<std::uint32_t> fan(star.size());
  for (std::uint32_t i = 0; i < star.size(); ++i) fan[i] = find(i);
  return fan;
}

void PatchWriter::retire(std::uint64_t id) {
  auto it = open_.find(id);
  if (it == open_.end()) return;
  Open& v = it->second;
  v.retired = true;
  // A pinched edge (core::split_non_manifold) needs both ends' fans: each end lists the edge as
  // a candidate when its own fan holds all the edge's triangles, and the edge is pinched when
  // both do. A vertex with a candidate whose other end has not retired waits for it.
  std::vector<std::uint64_t> candidates;
  std::vector<std::uint32_t> fan = fans(id, v, &candidates);
  bool pinched = false;
  std::vector<std::uint64_t> ready;
  for (std::uint32_t slot : v.star)
    for (std::uint64_t other : waiting_[slot].ids) {
      auto o = open_.find(other);
      if (other == id || o == open_.end() || !o->second.retired) continue;
      std::vector<std::uint64_t>& theirs = o->second.candidates;
      auto listed = std::find(theirs.begin(), theirs.end(), id);
      if (listed == theirs.end()) continue;
      theirs.erase(listed);  // answered: listed once, however many triangles the two share
      if (std::find(candidates.begin(), candidates.end(), other) != candidates.end()) {
        pinched_.insert(std::minmax(id, other));
        pinched = true;
      }
      if (--o->second.unanswered == 0) ready.push_back(other);
    }
  v.candidates.clear();
  for (std::uint64_t c : candidates) {
    auto o = open_.find(c);
    if (o != open_.end() && !o->second.retired) v.candidates.push_back(c);
  }
  v.unanswered = v.candidates.size();
  if (v.unanswered == 0) write_fans(id, pinched ? fans(id, v, nullptr) : fan);
  for (std::uint64_t r : ready) write_fans(r, fans(r, open_.at(r), nullptr));
}

void PatchWriter::write_fans(std::uint64_t id, const std::vector<std::uint32_t>& fan) {
  auto it = open_.find(id);
  const Open& v = it->second;
  const std::vector<std::uint32_t>& star = v.star;
  auto corner = [&](std::uint32_t slot) {
    const auto& ids = waiting_[slot].ids;
    return ids[0] == id ? 0 : ids[1] == id ? 1 : 2;
  };
  std::vector<std::vector<std::array<core::Vec3, 3>>> triangles(star.size());
  for (std::uint32_t i = 0; i < star.size(); ++i) triangles[fan[i]].push_back(waiting_[star[i]].positions);
  std::vector<std::uint32_t> fan_vertex(star.size(), kUnset);
  bool first = true;
  for (std::uint32_t i = 0; i < star.size(); ++i) {
    std::uint32_t& out = fan_vertex[fan[i]];
    if (out == kUnset) {
      const core::Vec3 normal = core::fan_normal(triangles[fan[i]]);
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
