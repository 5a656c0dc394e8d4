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
    const bool fresh = split_ ? open_.emplace(v.id, Open{v.position, {}, false, {}, 0, {}}).second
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
    if (it == open_.end() || it->second.retired) throw missing(t[k]);  // retired, its fans waiting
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

int PatchWriter::corner_of(std::uint64_t id, std::uint32_t slot) const {
  const auto& ids = waiting_[slot].ids;
  return ids[0] == id ? 0 : ids[1] == id ? 1 : 2;
}

std::vector<std::uint32_t> PatchWriter::fans(std::uint64_t id, const Open& v, std::vector<Candidate>* candidates) const {
  const std::vector<std::uint32_t>& star = v.star;
  auto corner = [&](std::uint32_t slot) { return corner_of(id, slot); };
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
  // The edges of three or more triangles, with their pairs, for the candidates.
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
    std::vector<std::vector<std::size_t>> groups;  // the edge's pinched groups, as positions in `around`
    for (const auto& [other, slots] : v.pinched) {
      if (other != uses[i].other) continue;
      groups.emplace_back();
      for (std::size_t k = i; k < j; ++k)
        if (std::binary_search(slots.begin(), slots.end(), star[uses[k].local])) groups.back().push_back(k - i);
    }
    if (!groups.empty()) pairs = core::pinched_pairs(around, pairs, groups);
    for (const auto& [x, y] : pairs) parent[find(uses[i + x].local)] = find(uses[i + y].local);
    if (candidates && j - i >= 3) shared.push_back({i, around, std::move(pairs)});
    i = j;
  }
  for (std::size_t n = 0; candidates && n < shared.size(); ++n) {
    const Shared& e = shared[n];
    std::vector<std::uint32_t> fan;
    for (std::size_t k = 0; k < e.around.size(); ++k) fan.push_back(find(uses[e.first + k].local));
    for (const std::vector<std::size_t>& group : core::pinch_candidates(e.around, e.pairs, fan)) {
      Candidate c{uses[e.first].other, {}};
      for (std::size_t k : group) c.slots.push_back(star[uses[e.first + k].local]);
      std::sort(c.slots.begin(), c.slots.end());
      candidates->push_back(std::move(c));
    }
  }
  std::vector<std::uint32_t> fan(star.size());
  for (std::uint32_t i = 0; i < star.size(); ++i) fan[i] = find(i);
  return fan;
}

void PatchWriter::retire(std::uint64_t id) {
  auto it = open_.find(id);
  if (it == open_.end() || it->second.retired) return;
  Open& v = it->second;
  v.retired = true;
  // A pinched edge (core::split_non_manifold) needs both ends' fans: each end lists as candidates
  // the groups of the edge's triangles that are all of one of its fans (by triangle), and a group
  // both list is pinched. A vertex with a candidate whose other end has not retired waits for it.
  std::vector<Candidate> candidates;
  const std::vector<std::uint32_t> fan = fans(id, v, &candidates);
  bool pinched = false;
  std::vector<std::uint64_t> ready;
  std::vector<std::uint64_t> neighbours;
  for (std::uint32_t slot : v.star)
    for (std::uint64_t other : waiting_[slot].ids)
      if (other != id) neighbours.push_back(other);
  std::sort(neighbours.begin(), neighbours.end());
  neighbours.erase(std::unique(neighbours.begin(), neighbours.end()), neighbours.end());
  for (std::uint64_t other : neighbours) {
    auto o = open_.find(other);
    if (o == open_.end() || !o->second.retired) continue;
    std::vector<Candidate>& theirs = o->second.candidates;
    const auto answered = std::stable_partition(theirs.begin(), theirs.end(), [&](const Candidate& c) { return c.other != id; });
    if (answered == theirs.end()) continue;
    for (auto c = answered; c != theirs.end(); ++c) {
      const bool mine = std::any_of(candidates.begin(), candidates.end(),
                                    [&](const Candidate& m) { return m.other == other && m.slots == c->slots; });
      if (!mine) continue;
      v.pinched.emplace_back(other, c->slots);
      o->second.pinched.emplace_back(id, c->slots);
      pinched = true;
    }
    theirs.erase(answered, theirs.end());
    if (--o->second.unanswered == 0) ready.push_back(other);
  }
  v.candidates.clear();
  std::vector<std::uint64_t> waited;
  for (Candidate& c : candidates) {
    auto o = open_.find(c.other);
    if (o == open_.end() || o->second.retired) continue;
    waited.push_back(c.other);
    v.candidates.push_back(std::move(c));
  }
  std::sort(waited.begin(), waited.end());
  v.unanswered = static_cast<std::size_t>(std::unique(waited.begin(), waited.end()) - waited.begin());
  if (v.unanswered == 0) write_fans(id, pinched ? fans(id, v, nullptr) : fan);
  for (std::uint64_t r : ready) write_fans(r, fans(r, open_.at(r), nullptr));
}

void PatchWriter::write_fans(std::uint64_t id, const std::vector<std::uint32_t>& fan) {
  auto it = open_.find(id);
  const Open& v = it->second;
  const std::vector<std::uint32_t>& star = v.star;
  auto corner = [&](std::uint32_t slot) { return corner_of(id, slot); };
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
    throw core::InvalidInput(std::to_string(open_.size()) +
                             " vertices were announced and never retired (or wait for a neighbour that never was)");
  writer_.finish();
}

}  // namespace convect::streaming
