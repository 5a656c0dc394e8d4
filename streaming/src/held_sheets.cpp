#include "held_sheets.hpp"

#include <algorithm>
#include <limits>
#include <unordered_map>
#include <unordered_set>

#include "convect/core/bubble_sides.hpp"
#include "convect/core/sheet_decision.hpp"

namespace convect::streaming {
namespace {

/// The vertices of `sheets`' free edges (one triangle of `sheets`, no other by `others_on`) that
/// lie within `steps` such edges of a vertex in `from`: where a small hole's rim meets `from`,
/// the whole rim.
std::unordered_set<std::uint32_t> free_edges_near(const std::vector<core::IdTriangle>& sheets,
                                                  const std::unordered_set<std::uint32_t>& from, std::size_t steps,
                                                  const std::function<std::uint32_t(std::uint32_t, std::uint32_t)>& others_on) {
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> along;  // vertex: its free edges' other ends
  const core::TriangleEdges edges(sheets);
  for (std::uint32_t e = 0; e < edges.size(); ++e) {
    const auto [a, b] = edges.ends(e);
    if (edges.count(e) != 1 || others_on(a, b) != 0) continue;
    along[a].push_back(b);
    along[b].push_back(a);
  }
  std::unordered_set<std::uint32_t> reached;
  std::vector<std::uint32_t> ring;
  for (const auto& [v, ends] : along)
    if (from.count(v)) reached.insert(v), ring.push_back(v);
  for (std::size_t step = 0; step < steps && !ring.empty(); ++step) {
    std::vector<std::uint32_t> next;
    for (std::uint32_t v : ring)
      for (std::uint32_t w : along.at(v))
        if (reached.insert(w).second) next.push_back(w);
    ring.swap(next);
  }
  return reached;
}

/// The vertices of the bubbles (components of `bubbles` joined across edges) that have a facet
/// `written` refuses.
std::unordered_set<std::uint32_t> unwritten_bubbles(const std::vector<core::IdTriangle>& bubbles,
                                                    const std::function<bool(const core::IdTriangle&)>& written) {
  core::UnionFind parts = core::TriangleEdges(bubbles).components();
  std::unordered_set<std::uint32_t> waiting_parts;
  for (std::uint32_t i = 0; i < bubbles.size(); ++i)
    if (!written(bubbles[i])) waiting_parts.insert(parts.root(i));
  std::unordered_set<std::uint32_t> out;
  for (std::uint32_t i = 0; i < bubbles.size(); ++i)
    if (waiting_parts.count(parts.root(i))) out.insert(bubbles[i].begin(), bubbles[i].end());
  return out;
}

}  // namespace

void HeldSheets::add(const std::array<PatchVertex, 3>& vertices, const std::array<bool, 3>& announced,
                     std::uint32_t newest_arrival, bool bubble) {
  core::IdTriangle t;
  for (int k = 0; k < 3; ++k) t[k] = static_cast<std::uint32_t>(vertices[k].id);
  std::uint32_t slot;
  if (free_slots_.empty()) {
    slot = static_cast<std::uint32_t>(facets_.size());
    facets_.push_back({t, newest_arrival, bubble, 3});
    parent_.push_back(slot);
  } else {
    slot = free_slots_.back();
    free_slots_.pop_back();
    facets_[slot] = {t, newest_arrival, bubble, 3};
    parent_[slot] = slot;
  }
  members_[slot] = {slot};
  open_corners_[slot] = 3;  // a facet arrives before its vertices retire
  for (int k = 0; k < 3; ++k) {
    Vertex& v = vertices_.try_emplace(vertices[k].id, Vertex{vertices[k].position, false, false, {}}).first->second;
    v.announced = v.announced || announced[k];
    v.facets.push_back(slot);
  }
  for (int k = 0; k < 3; ++k) {
    const std::uint64_t key = core::edge_key(t[k], t[(k + 1) % 3]);
    HeldEdge& edge = held_edges_[key];
    if (edge.first != kNone) {
      // Join the two sheets: the smaller's slots go to the larger.
      std::uint32_t a = root(slot), b = root(edge.first);
      if (a == b) continue;
      if (members_[a].size() < members_[b].size()) std::swap(a, b);
      if (b == writing_) writing_ = a;
      std::vector<std::uint32_t>& into = members_[a];
      into.insert(into.end(), members_[b].begin(), members_[b].end());
      open_corners_[a] += open_corners_[b];
      members_.erase(b);
      open_corners_.erase(b);
      parent_[b] = a;
      continue;
    }
    // A new edge of held facets: the surface facets already on it move to held_edges_.
    edge.first = slot;
    const std::uint32_t* surface = surface_edges_.find(key);
    if (!surface) continue;
    edge.surface = *surface;
    surface_edges_.erase(key);
  }
}

std::uint32_t HeldSheets::root(std::uint32_t slot) {
  while (parent_[slot] != slot) slot = parent_[slot] = parent_[parent_[slot]];
  return slot;
}

void HeldSheets::add_surface(const std::array<std::uint64_t, 3>& ids) {
  for (int k = 0; k < 3; ++k) {
    const auto a = static_cast<std::uint32_t>(ids[k]), b = static_cast<std::uint32_t>(ids[(k + 1) % 3]);
    const std::uint64_t key = core::edge_key(a, b);
    if (HeldEdge* thin = held_edges_.find(key)) {
      ++thin->surface;
      continue;
    }
    ++surface_edges_[key];
  }
}

void HeldSheets::forget_retired_surface_edges() {
  // Only a new thin facet reads surface_edges_, and its vertices have not retired: an edge on a
  // retired vertex is never read again, and goes at the next purge (no edge on a vertex is made
  // after it retires). A purge when the edges have doubled, or the retired ones outnumber them,
  // costs a pass each: amortized, less than a list of edges per vertex to erase them one by one.
  if (surface_edges_.size() <= 2 * surface_edges_kept_ + 4096 &&
      retired_since_purge_.size() <= surface_edges_.size() + 4096)
    return;
  std::sort(retired_since_purge_.begin(), retired_since_purge_.end());
  auto gone = [&](std::uint32_t v) {
    return std::binary_search(retired_since_purge_.begin(), retired_since_purge_.end(), v);
  };
  surface_edges_.erase_if([&](std::uint64_t edge, std::uint32_t) {
    return gone(static_cast<std::uint32_t>(edge >> 32)) || gone(static_cast<std::uint32_t>(edge));
  });
  retired_since_purge_.clear();
  surface_edges_kept_ = surface_edges_.size();
}

void HeldSheets::retired(std::uint64_t id) {
  retired_since_purge_.push_back(static_cast<std::uint32_t>(id));
  forget_retired_surface_edges();
  auto v = vertices_.find(id);
  if (v == vertices_.end()) return;
  v->second.retired = true;
  for (std::uint32_t slot : v->second.facets) {
    --facets_[slot].unretired;
    const std::uint32_t r = root(slot);
    if (--open_corners_.at(r) == 0) complete_.push_back(r);
  }
}

std::uint64_t HeldSheets::take_complete(Patch& patch, std::size_t min_sheet, std::size_t fill_holes, bool all,
                                        const std::function<void(std::uint32_t)>& kept) {
  std::vector<std::uint32_t> roots;
  if (all) {
    for (const auto& [r, slots] : members_) roots.push_back(r);
    std::sort(roots.begin(), roots.end());
  } else {
    roots.swap(complete_);
  }
  complete_.clear();
  std::uint64_t count = 0;
  for (std::uint32_t r : roots) {
    auto sheet = members_.find(r);
    if (sheet == members_.end()) continue;
    const std::vector<std::uint32_t> slots = std::move(sheet->second);
    members_.erase(sheet);
    open_corners_.erase(r);
    if (r != writing_) {
      decide(slots, false, patch, min_sheet, fill_holes, kept, count, 0);
      continue;
    }
    // The last of a sheet written in parts: the whole faces as core::orient_sheets turns a sheet.
    writing_ = kNone;
    decide(slots, false, patch, min_sheet, fill_holes, kept, count, sheet_tag_);
    if (!core::faces_forward(written_)) patch.turned_sheets.push_back(sheet_tag_);
  }
  return count;
}

std::uint64_t HeldSheets::take_settled(Patch& patch, std::size_t min_sheet, std::size_t fill_holes, std::size_t least,
                                       const std::function<void(std::uint32_t)>& kept) {
  // One sheet at a time is written in parts: two written apart could meet later, oriented
  // against each other. Another waits until it joins that one or is complete.
  std::vector<std::uint32_t> roots;
  if (writing_ != kNone) {
    roots.push_back(writing_);
  } else {
    for (const auto& [r, slots] : members_)
      if (slots.size() >= least && open_corners_.at(r) > 0) roots.push_back(r);
    std::sort(roots.begin(), roots.end());
  }
  std::uint64_t count = 0;
  for (std::uint32_t r : roots) {
    const std::vector<std::uint32_t>& slots = members_.at(r);
    const auto settled = static_cast<std::size_t>(
        std::count_if(slots.begin(), slots.end(), [&](std::uint32_t s) { return facets_[s].unretired == 0; }));
    if (settled < least) continue;
    const std::size_t held = slots.size();
    if (writing_ == kNone) {  // a new sheet written in parts
      sheet_tag_ = ++sheet_tags_;
      written_ = {};
    }
    const std::vector<std::uint32_t> rest = decide(slots, true, patch, min_sheet, fill_holes, kept, count, sheet_tag_);
    // The rest, one sheet now (it may fall apart without the part: it then completes as one).
    const std::uint32_t open = open_corners_.at(r);
    members_.erase(r);
    open_corners_.erase(r);
    for (std::uint32_t s : rest) parent_[s] = rest.front();
    open_corners_[rest.front()] = open;
    members_[rest.front()] = rest;
    writing_ = rest.front();
    settled_facets_ += held - rest.size();
    ++settled_parts_;
    break;
  }
  return count;
}

std::vector<std::uint32_t> HeldSheets::decide(const std::vector<std::uint32_t>& slots, bool as_it_stands, Patch& patch,
                                              std::size_t min_sheet, std::size_t fill_holes,
                                              const std::function<void(std::uint32_t)>& kept, std::uint64_t& kept_count,
                                              std::uint32_t sheet) {
  std::vector<core::IdTriangle> thin, bubbles;
  std::vector<std::uint32_t> thin_slots, bubble_slots;
  for (std::uint32_t s : slots) {
    if (facets_[s].bubble) {
      bubbles.push_back(facets_[s].ids);
      bubble_slots.push_back(s);
      continue;
    }
    thin.push_back(facets_[s].ids);
    thin_slots.push_back(s);
  }
  // As it stands: the edges a later facet may still join (a vertex not retired) are held, and
  // only what lies on retired vertices is written; the rest stays, with the edges it shares.
  auto retired = [&](std::uint32_t id) { return vertices_.at(id).retired; };
  // Written: the facets on retired vertices farther than kSettledMargin facets from any other,
  // which the convection on thin parts might reach from the rest once it is complete.
  std::unordered_set<std::uint32_t> near;
  const std::uint32_t sheet_root = slots.empty() ? kNone : root(slots.front());
  auto hold_near = [&](std::unordered_set<std::uint32_t> reach) {  // `reach` and kSettledMargin rings around it
    std::vector<std::uint32_t> ring(reach.begin(), reach.end());
    for (int r = 0; r < kSettledMargin; ++r) {
      std::vector<std::uint32_t> grown;
      for (std::uint32_t v : ring)
        for (std::uint32_t s : vertices_.at(v).facets) {
          if (root(s) != sheet_root) continue;  // another sheet's
          for (std::uint32_t w : facets_[s].ids)
            if (reach.insert(w).second) grown.push_back(w);
        }
      ring.swap(grown);
    }
    near.insert(reach.begin(), reach.end());
  };
  if (as_it_stands) {
    std::unordered_set<std::uint32_t> unretired;
    for (std::uint32_t s : slots)
      if (facets_[s].unretired != 0) unretired.insert(facets_[s].ids.begin(), facets_[s].ids.end());
    hold_near(std::move(unretired));
  }
  auto written = [&](const core::IdTriangle& t) { return !(near.count(t[0]) || near.count(t[1]) || near.count(t[2])); };
  core::SheetBoundary boundary;
  if (as_it_stands) boundary.attached = [&](std::uint32_t a, std::uint32_t b) { return !retired(a) || !retired(b); };
  if (!written_along_.empty())
    boundary.traversed = [&](std::uint32_t a, std::uint32_t b) {
      const auto w = written_along_.find(core::edge_key(a, b));
      return w == written_along_.end() ? 0 : w->second.first == a ? 1 : w->second.first == b ? -1 : 0;
    };
  const core::SheetDecision d = core::decide_sheets(
      thin, bubbles, [&](std::uint32_t a, std::uint32_t b) { return held_edges_.at(core::edge_key(a, b)).surface; },
      [&](std::uint32_t id) { return vertices_.at(id).position; }, min_sheet, fill_holes, boundary);
  if (as_it_stands) {
    // A small hole whose rim reaches the facets not written yet is closed once it is decided whole:
    // written now, its rim would leave the rest an open chain of free edges, never closed. And a
    // bubble fills a hole as a whole (core/bubble_sides.hpp). Both wait, with the margin around.
    std::unordered_set<std::uint32_t> waiting = free_edges_near(
        d.sheets, near, fill_holes, [&](std::uint32_t a, std::uint32_t b) {
          const HeldEdge* on = held_edges_.find(core::edge_key(a, b));
          return on ? on->surface : 0u;
        });
    const std::unordered_set<std::uint32_t> bubbles_left = unwritten_bubbles(bubbles, written);
    waiting.insert(bubbles_left.begin(), bubbles_left.end());
    hold_near(std::move(waiting));
  }
  std::vector<std::uint32_t> rest;
  std::unordered_set<std::uint64_t> rest_edges;
  for (std::uint32_t s : slots) {
    const core::IdTriangle& t = facets_[s].ids;
    if (written(t)) continue;
    rest.push_back(s);
    for (int k = 0; k < 3; ++k) rest_edges.insert(core::edge_key(t[k], t[(k + 1) % 3]));
  }
  for (std::size_t i = 0; i < thin.size(); ++i) {
    if (!d.kept[i] || !written(thin[i])) continue;
    kept(facets_[thin_slots[i]].arrival);
    ++kept_count;
  }
  for (std::uint32_t i : d.sides) {
    if (!written(bubbles[i])) continue;
    kept(facets_[bubble_slots[i]].arrival);
    ++bubble_sides_;
  }
  for (const core::IdTriangle& t : d.fillers) {
    if (!written(t)) continue;
    // A filler's lag is that of its newest vertex's facets: the newest arrival among them.
    std::uint32_t arrival = 0;
    for (std::uint32_t id : t)
      for (std::uint32_t s : vertices_.at(id).facets) arrival = std::max(arrival, facets_[s].arrival);
    kept(arrival);
    ++hole_fillers_;
  }
  if (!as_it_stands) {  // a part's fins and rim samples are counted once its sheet is decided whole
    sheet_fins_ += d.fins;
    rim_samples_ += d.rim_samples;
  }
  for (const core::IdTriangle& t : d.sheets) {
    if (!written(t)) continue;
    for (std::uint32_t id : t) {
      Vertex& v = vertices_.at(id);
      if (v.announced) continue;
      v.announced = true;
      patch.new_vertices.push_back({id, v.position});
    }
    if (sheet != 0) {
      patch.triangle_sheets.resize(patch.triangles.size(), 0);
      patch.triangle_sheets.push_back(sheet);
      written_.add(vertices_.at(t[0]).position, vertices_.at(t[1]).position, vertices_.at(t[2]).position);
    }
    patch.triangles.push_back({t[0], t[1], t[2]});
    // Along the rest: one more surface triangle there, and the way it goes.
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t key = core::edge_key(t[k], t[(k + 1) % 3]);
      if (!rest_edges.count(key)) continue;
      ++held_edges_.at(key).surface;
      const auto [along, fresh] = written_along_.emplace(key, std::make_pair(t[k], t[(k + 1) % 3]));
      if (!fresh && along->second.first != t[k]) along->second = {kNone, kNone};  // both ways: says neither
    }
  }
  // The decided facets' vertices have all retired: one that no other held facet uses leaves, and
  // its retirement, held back, is sent if it was announced.
  for (std::uint32_t s : slots) {
    const core::IdTriangle& t = facets_[s].ids;
    if (!written(t)) continue;
    for (int k = 0; k < 3; ++k) {
      // An edge of retired vertices gets no later facet; one the rest shares stays for it.
      const std::uint64_t key = core::edge_key(t[k], t[(k + 1) % 3]);
      if (!rest_edges.count(key)) {
        held_edges_.erase(key);
        written_along_.erase(key);
      } else if (HeldEdge* edge = held_edges_.find(key)) {
        edge->first = kNone;  // its written facet is gone: a later facet on it joins no sheet there
      }
      auto v = vertices_.find(t[k]);
      if (v == vertices_.end()) continue;
      std::vector<std::uint32_t>& on = v->second.facets;
      on.erase(std::remove(on.begin(), on.end(), s), on.end());
      if (!on.empty()) continue;
      if (v->second.announced) patch.retired.push_back(v->first);
      vertices_.erase(v);
    }
    free_slots_.push_back(s);
  }
  return rest;
}

double HeldSheets::lowest_unannounced(Axis axis) const {
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& [id, v] : vertices_)
    if (!v.announced) lowest = std::min(lowest, coordinate(v.position, axis));
  return lowest;
}

}  // namespace convect::streaming
