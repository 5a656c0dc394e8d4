#include "convect/streaming/patch_writer.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "convect/core/error.hpp"
#include "convect/core/manifold_split.hpp"
#include "convect/core/surface_normals.hpp"
#include "convect/core/surface_smoothing.hpp"
#include "sample_window.hpp"

namespace convect::streaming {
namespace {

constexpr std::uint32_t kUnset = std::numeric_limits<std::uint32_t>::max();

}  // namespace

PatchWriter::PatchWriter(const std::string& path, core::MeshFormat format, bool split)
    : writer_(path, format, split), split_(split) {}

PatchWriter::~PatchWriter() = default;

void PatchWriter::smooth(Axis axis, int k, double radius) {
  if (!split_) throw std::logic_error("PatchWriter::smooth: the smoothing is the default surface's (split mode)");
  window_ = std::make_unique<SampleWindow>(axis, k, radius);
  axis_ = axis;
}

void PatchWriter::take_samples(const std::vector<core::Vec3>& points, double next_lower_bound) {
  window_->add(points, next_lower_bound);
  max_samples_ = std::max<std::uint64_t>(max_samples_, window_->size());
}

void PatchWriter::take(const Patch& p) {
  ++patches_;
  floor_ = p.announce_floor;
  const std::string where = "patch " + std::to_string(patches_) + ": ";
  for (const PatchVertex& v : p.new_vertices) {
    bool fresh;
    if (split_) {
      auto [at, made] = open_.try_emplace(v.id);
      if (made) at->second.corner = add_corner(v.id, v.position);
      fresh = made;
    } else {
      fresh = index_.emplace(v.id, writer_.add_vertex(v.position)).second;
    }
    if (!fresh) throw core::InvalidInput(where + "vertex " + std::to_string(v.id) + " announced twice");
  }
  for (std::size_t i = 0; i < p.triangles.size(); ++i)
    take_triangle(p.triangles[i], i < p.triangle_sheets.size() ? p.triangle_sheets[i] : 0, where);
  turned_.insert(p.turned_sheets.begin(), p.turned_sheets.end());
  max_open_ = std::max<std::uint64_t>(max_open_, split_ ? open_.size() : index_.size());
  for (std::uint64_t id : p.retired) {
    if (split_) {
      retire(id);
    } else {
      index_.erase(id);
    }
  }
  if (split_) settle();
}

void PatchWriter::take_triangle(const std::array<std::uint64_t, 3>& t, std::uint32_t sheet, const std::string& where) {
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
    writer_.add_triangle(tri, sheet);
    return;
  }
  Waiting w{{}, {kUnset, kUnset, kUnset}, sheet};
  std::array<Open*, 3> ends{};
  for (int k = 0; k < 3; ++k) {
    auto it = open_.find(t[k]);
    if (it == open_.end() || it->second.retired) throw missing(t[k]);  // retired, its fans waiting
    ends[k] = &it->second;
    w.corner[k] = it->second.corner;
  }
  for (std::uint32_t c : w.corner) ++corners_[c].users;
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
  if (window_) {  // its corners are placed once retired, after it arrived
    if (slot >= output_.size()) output_.resize(slot + 1);
    output_[slot] = {position(slot, 0), position(slot, 1), position(slot, 2)};
  }
}

std::uint32_t PatchWriter::add_corner(std::uint64_t id, const core::Vec3& position) {
  if (free_corners_.empty()) {
    corners_.push_back({id, position, 1});
    return static_cast<std::uint32_t>(corners_.size() - 1);
  }
  const std::uint32_t c = free_corners_.back();
  free_corners_.pop_back();
  corners_[c] = {id, position, 1};
  return c;
}

void PatchWriter::release_corner(std::uint32_t c) {
  if (--corners_[c].users == 0) free_corners_.push_back(c);
}

std::array<std::uint64_t, 3> PatchWriter::ids(std::uint32_t slot) const {
  const auto& c = waiting_[slot].corner;
  return {corners_[c[0]].id, corners_[c[1]].id, corners_[c[2]].id};
}

int PatchWriter::corner_of(std::uint64_t id, std::uint32_t slot) const {
  const auto& c = waiting_[slot].corner;
  return corners_[c[0]].id == id ? 0 : corners_[c[1]].id == id ? 1 : 2;
}

std::vector<std::uint32_t> PatchWriter::fans(std::uint64_t id, const Open& v) const { return fans(id, v, FanQuery{}); }

std::vector<std::uint32_t> PatchWriter::fans(std::uint64_t id, const Open& v, const FanQuery& query) const {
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
    const std::array<std::uint64_t, 3> t = ids(star[i]);
    const int k = corner(star[i]);
    const int next = (k + 1) % 3, prev = (k + 2) % 3;
    uses.push_back({t[next], i, true, position(star[i], next), position(star[i], prev)});
    uses.push_back({t[prev], i, false, position(star[i], prev), position(star[i], next)});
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
    auto pairs = core::continuing_pairs(position(v), uses[i].other_position, around);
    std::vector<std::vector<std::size_t>> groups;  // the edge's pinched groups, as positions in `around`
    for (const auto& [other, slots] : v.about().pinched) {
      if (other != uses[i].other) continue;
      groups.emplace_back();
      for (std::size_t k = i; k < j; ++k)
        if (std::binary_search(slots.begin(), slots.end(), star[uses[k].local])) groups.back().push_back(k - i);
    }
    if (!groups.empty()) pairs = core::pinched_pairs(around, pairs, groups);
    // An untangled edge (or the pairing untangle() tries) has its own pairs.
    const SlotPairs* fixed = query.trial && query.trial->first == uses[i].other ? query.trial : nullptr;
    for (const SlotPairs& u : v.about().untangled)
      if (!fixed && u.first == uses[i].other) fixed = &u;
    if (fixed) {
      auto position = [&](std::uint32_t slot) {  // the slots are this edge's (untangle())
        std::size_t k = i;
        while (k + 1 < j && star[uses[k].local] != slot) ++k;
        return k - i;
      };
      pairs.clear();
      for (const auto& [a, b] : fixed->second) pairs.emplace_back(position(a), position(b));
    }
    for (const auto& [x, y] : pairs) parent[find(uses[i + x].local)] = find(uses[i + y].local);
    if ((query.candidates || query.knots) && j - i >= 3) shared.push_back({i, around, std::move(pairs)});
    i = j;
  }
  for (const Shared& e : shared) {
    std::vector<std::uint32_t> fan;
    for (std::size_t k = 0; k < e.around.size(); ++k) fan.push_back(find(uses[e.first + k].local));
    for (std::size_t k = 0; query.knots && e.around.size() <= core::kMaxUntangledTriangles && k < fan.size(); ++k)
      if (std::count(fan.begin(), fan.end(), fan[k]) >= 3) {  // tangled needs this at both ends
        query.knots->push_back(uses[e.first].other);
        break;
      }
    if (!query.candidates) continue;
    for (const std::vector<std::size_t>& group : core::pinch_candidates(e.around, e.pairs, fan)) {
      Candidate c{uses[e.first].other, {}};
      for (std::size_t k : group) c.slots.push_back(star[uses[e.first + k].local]);
      std::sort(c.slots.begin(), c.slots.end());
      query.candidates->push_back(std::move(c));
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
  std::vector<std::uint64_t> knots;
  const std::vector<std::uint32_t> fan = fans(id, v, {&candidates, &knots, nullptr});
  if (!knots.empty()) v.more().knots = std::move(knots);  // retire() runs once: the links are new
  bool pinched = false;
  for (std::uint64_t other : neighbours(id, v)) {
    auto o = open_.find(other);
    if (o == open_.end() || !o->second.retired || !o->second.links) continue;
    std::vector<Candidate>& theirs = o->second.links->candidates;
    const auto answered = std::stable_partition(theirs.begin(), theirs.end(), [&](const Candidate& c) { return c.other != id; });
    if (answered == theirs.end()) continue;
    for (auto c = answered; c != theirs.end(); ++c) {
      const bool mine = std::any_of(candidates.begin(), candidates.end(),
                                    [&](const Candidate& m) { return m.other == other && m.slots == c->slots; });
      if (!mine) continue;
      v.more().pinched.emplace_back(other, c->slots);
      o->second.links->pinched.emplace_back(id, c->slots);
      pinched = true;
    }
    theirs.erase(answered, theirs.end());
    --o->second.links->unanswered;  // at 0, settle() writes it
  }
  std::vector<std::uint64_t> waited;
  for (Candidate& c : candidates) {
    auto o = open_.find(c.other);
    if (o == open_.end() || o->second.retired) continue;
    waited.push_back(c.other);
    v.more().candidates.push_back(std::move(c));
  }
  std::sort(waited.begin(), waited.end());
  if (!waited.empty())
    v.more().unanswered = static_cast<std::size_t>(std::unique(waited.begin(), waited.end()) - waited.begin());
  if (v.about().unanswered == 0 && v.about().knots.empty() && !window_) {
    write_fans(id, pinched ? fans(id, v) : fan);
  } else {
    unsettled_.push_back(id);  // written by settle()
  }
}

std::vector<std::uint64_t> PatchWriter::neighbours(std::uint64_t id, const Open& v) const {
  std::vector<std::uint64_t> near;
  for (std::uint32_t slot : v.star)
    for (std::uint64_t other : ids(slot))
      if (other != id) near.push_back(other);
  std::sort(near.begin(), near.end());
  near.erase(std::unique(near.begin(), near.end()), near.end());
  return near;
}

bool PatchWriter::ready(std::uint64_t id, const Open& v) const {
  if (!v.about().placed) return false;
  for (std::uint64_t other : neighbours(id, v)) {
    auto o = open_.find(other);
    if (o != open_.end() && !o->second.about().placed) return false;  // one no longer open is written: placed
  }
  return true;
}

void PatchWriter::place_vertices() {
  // core::smooth_vertices, a vertex at a time: its target once its samples are in, its first
  // pass once it retired and its neighbours' targets are known, its place once its neighbours'
  // first passes are too (where its own did not let it move). Neighbours stay open meanwhile:
  // a vertex is written only once its neighbours are placed.
  for (auto& [id, v] : open_)
    if (!v.about().target) v.more().target = window_->target(position(v));
  // The fan of v with local numbers: v is 0, its neighbours 1, 2, ... in `near`'s order.
  struct Local {
    std::vector<const Open*> corner;
    std::vector<core::Triangle> fan;
  };
  auto local = [&](std::uint64_t id, const Open& v, const std::vector<std::uint64_t>& near) {
    Local l{{&v}, {}};
    for (std::uint64_t other : near) l.corner.push_back(&open_.at(other));
    auto number = [&](std::uint64_t other) {
      return other == id ? 0u : static_cast<std::uint32_t>(std::lower_bound(near.begin(), near.end(), other) - near.begin() + 1);
    };
    for (std::uint32_t slot : v.star) {
      const std::array<std::uint64_t, 3> t = ids(slot);
      l.fan.push_back({number(t[0]), number(t[1]), number(t[2])});
    }
    return l;
  };
  // Every open vertex has its links from here on (its target above).
  auto position_of = [&](const Local& l) { return [&](std::uint32_t n) { return position(*l.corner[n]); }; };
  auto target_of = [&](const Local& l) { return [&](std::uint32_t n) { return *l.corner[n]->links->target; }; };
  for (auto& [id, v] : open_) {
    Links& m = *v.links;
    if (m.first_pass || !v.retired || !m.target) continue;
    const std::vector<std::uint64_t> near = neighbours(id, v);
    if (std::any_of(near.begin(), near.end(), [&](std::uint64_t o) { return !open_.at(o).links->target; })) continue;
    const Local l = local(id, v, near);
    m.first_pass = core::moves_in_first_pass(0, l.fan, position_of(l), target_of(l));
  }
  for (auto& [id, v] : open_) {
    Links& m = *v.links;
    if (m.placed || !m.first_pass) continue;
    bool moves = *m.first_pass;
    if (!moves && *m.target != position(v)) {
      const std::vector<std::uint64_t> near = neighbours(id, v);
      if (std::any_of(near.begin(), near.end(), [&](std::uint64_t o) { return !open_.at(o).links->first_pass; })) continue;
      const Local l = local(id, v, near);
      moves = core::moves_in_second_pass(0, l.fan, position_of(l), target_of(l),
                                         [&](std::uint32_t n) { return *l.corner[n]->links->first_pass; });
      smoothing_held_ += !moves;
    }
    smoothed_ += moves;
    m.placed = true;
    const core::Vec3 at = moves ? *m.target : position(v);
    for (std::uint32_t slot : v.star) output_[slot][corner_of(id, slot)] = at;
  }
  // A vertex still to come lies above the floor; one waiting for its target may lie below.
  double floor = floor_;
  for (const auto& [id, v] : open_)
    if (!v.links->target) floor = std::min(floor, coordinate(position(v), axis_));
  window_->forget_below(floor);
}

void PatchWriter::settle() {
  if (window_) place_vertices();
  for (bool progress = true; progress;) {
    progress = false;
    for (std::size_t n = 0; n < unsettled_.size(); ++n) {
      const std::uint64_t id = unsettled_[n];
      Open& v = open_.at(id);
      if (v.about().unanswered > 0 || (window_ && !ready(id, v))) continue;
      if (v.links) {
        std::vector<std::uint64_t>& knots = v.links->knots;
        knots.erase(std::remove_if(knots.begin(), knots.end(), [&](std::uint64_t other) { return untangle(id, other); }),
                    knots.end());
        if (!knots.empty()) continue;
      }
      write_fans(id, fans(id, v));
      unsettled_[n--] = unsettled_.back();
      unsettled_.pop_back();
      progress = true;
    }
  }
}

bool PatchWriter::untangle(std::uint64_t a, std::uint64_t b) {
  // b written already, or b retired and no fan there holds three of the edge's triangles: not
  // tangled (b would have waited for a otherwise).
  auto found = open_.find(b);
  if (found == open_.end()) return true;
  Open& ob = found->second;
  if (!ob.retired || ob.about().unanswered > 0) return false;
  const std::vector<std::uint64_t>& knots_b = ob.about().knots;
  if (std::find(knots_b.begin(), knots_b.end(), a) == knots_b.end()) return true;
  Open& oa = open_.at(a);
  // The shared edges (three or more triangles) at either end, the knot among them, and the fans
  // at their far ends: of a vertex written, the copy each triangle got; of a vertex retired, its
  // fans now (its pinches decided); a vertex still to retire is waited for.
  struct Edge {
    std::uint64_t end, far;
    std::vector<std::uint32_t> slots;
  };
  std::vector<Edge> near;
  for (std::uint64_t end : {a, b}) {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> uses;  // other end, slot
    for (std::uint32_t slot : (end == a ? oa : ob).star)
      for (std::uint64_t w : ids(slot))
        if (w != end) uses.emplace_back(w, slot);
    std::sort(uses.begin(), uses.end());
    for (std::size_t i = 0, j; i < uses.size(); i = j) {
      for (j = i; j < uses.size() && uses[j].first == uses[i].first; ++j) {}
      if (j - i < 3 || (end == b && uses[i].first == a)) continue;
      Edge e{end, uses[i].first, {}};
      for (std::size_t k = i; k < j; ++k) e.slots.push_back(uses[k].second);
      near.push_back(std::move(e));
    }
  }
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> far_fans;  // of retired far ends
  for (const Edge& e : near) {
    if (e.far == a || e.far == b || far_fans.count(e.far)) continue;
    auto w = open_.find(e.far);
    if (w == open_.end()) continue;
    if (!w->second.retired || w->second.about().unanswered > 0) return false;
    far_fans[e.far] = fans(e.far, w->second);
  }
  auto fan_in = [&](const Open& o, const std::vector<std::uint32_t>& fan, std::uint32_t slot) {
    return fan[std::find(o.star.begin(), o.star.end(), slot) - o.star.begin()];
  };
  // The tangled edges among them, a pairing assumed for the knot.
  auto count = [&](const SlotPairs* at_a, const SlotPairs* at_b, bool knot_only) {
    const std::vector<std::uint32_t> fa = fans(a, oa, {nullptr, nullptr, at_a});
    const std::vector<std::uint32_t> fb = fans(b, ob, {nullptr, nullptr, at_b});
    auto label = [&](std::uint64_t x, std::uint32_t slot) -> std::uint64_t {
      if (x == a) return fan_in(oa, fa, slot);
      if (x == b) return fan_in(ob, fb, slot);
      auto w = far_fans.find(x);
      if (w != far_fans.end()) return fan_in(open_.at(x), w->second, slot);
      return waiting_[slot].out[corner_of(x, slot)];
    };
    std::size_t n = 0;
    for (const Edge& e : near) {
      if (knot_only && !(e.end == a && e.far == b)) continue;
      std::vector<std::pair<std::uint64_t, std::uint64_t>> ends;
      for (std::uint32_t slot : e.slots) ends.emplace_back(label(e.end, slot), label(e.far, slot));
      n += core::passes_more_than_twice(std::move(ends));
    }
    return n;
  };
  std::vector<std::uint64_t>& knots = ob.links->knots;  // a is among them
  knots.erase(std::remove(knots.begin(), knots.end(), a), knots.end());
  if (count(nullptr, nullptr, true) == 0) return true;
  const std::vector<std::uint32_t>& slots =
      std::find_if(near.begin(), near.end(), [&](const Edge& e) { return e.end == a && e.far == b; })->slots;
  std::vector<core::EdgeTriangle> around;
  for (std::uint32_t slot : slots) {
    const int k = corner_of(a, slot);
    const bool forward = ids(slot)[(k + 1) % 3] == b;
    around.push_back({forward, position(slot, forward ? (k + 2) % 3 : (k + 1) % 3)});
  }
  std::size_t best = count(nullptr, nullptr, false);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> chosen;
  for (const auto& pairs : core::orientable_pairings(position(oa), position(ob), around)) {
    SlotPairs at_a{b, {}}, at_b{a, {}};
    for (const auto& [x, y] : pairs) at_a.second.emplace_back(slots[x], slots[y]);
    at_b.second = at_a.second;
    const std::size_t n = count(&at_a, &at_b, false);
    if (n < best) best = n, chosen = at_a.second;
  }
  if (chosen.empty()) return true;
  oa.more().untangled.push_back({b, chosen});
  ob.more().untangled.push_back({a, chosen});
  ++untangled_edges_;
  return true;
}

void PatchWriter::write_fans(std::uint64_t id, const std::vector<std::uint32_t>& fan) {
  auto it = open_.find(id);
  const Open& v = it->second;
  const std::vector<std::uint32_t>& star = v.star;
  auto corner = [&](std::uint32_t slot) { return corner_of(id, slot); };
  std::vector<std::vector<std::array<core::Vec3, 3>>> triangles(star.size());
  for (std::uint32_t i = 0; i < star.size(); ++i) triangles[fan[i]].push_back(output(star[i]));
  // A fan's sheet: that of all its triangles; a sheet sharing a fan with others is never turned.
  constexpr std::uint32_t kMixed = kUnset - 1;
  std::vector<std::uint32_t> fan_sheet(star.size(), kUnset);
  for (std::uint32_t i = 0; i < star.size(); ++i) {
    std::uint32_t& sheet = fan_sheet[fan[i]];
    const std::uint32_t own = waiting_[star[i]].sheet;
    sheet = sheet == kUnset || sheet == own ? own : kMixed;
  }
  for (std::uint32_t i = 0; i < star.size(); ++i)
    if (fan_sheet[fan[i]] == kMixed && waiting_[star[i]].sheet != 0) pinned_.insert(waiting_[star[i]].sheet);
  std::vector<std::uint32_t> fan_vertex(star.size(), kUnset);
  bool first = true;
  for (std::uint32_t i = 0; i < star.size(); ++i) {
    std::uint32_t& out = fan_vertex[fan[i]];
    if (out == kUnset) {
      const core::Vec3 normal = core::fan_normal(triangles[fan[i]]);
      const std::uint32_t sheet = fan_sheet[fan[i]] == kMixed ? 0 : fan_sheet[fan[i]];
      out = writer_.add_vertex(output(star[i])[corner(star[i])], &normal, sheet);
      added_vertices_ += !first;
      first = false;
    }
    Waiting& w = waiting_[star[i]];
    w.out[corner(star[i])] = out;
    if (std::find(w.out.begin(), w.out.end(), kUnset) == w.out.end()) {
      writer_.add_triangle({w.out[0], w.out[1], w.out[2]}, w.sheet);
      free_slots_.push_back(star[i]);
      for (std::uint32_t c : w.corner) release_corner(c);
    }
  }
  const std::uint32_t own = v.corner;
  open_.erase(it);
  release_corner(own);
}

void PatchWriter::finish() {
  if (window_) window_->finish();
  if (split_) settle();
  if (!open_.empty())
    throw core::InvalidInput(std::to_string(open_.size()) +
                             " vertices were announced and never retired (or wait for a neighbour that never was)");
  for (std::uint32_t sheet : turned_)
    if (!pinned_.count(sheet)) {
      writer_.reverse(sheet);
      ++turned_count_;
    }
  writer_.finish();
}

}  // namespace convect::streaming
