#include "convect/proto/patch_messages.hpp"

#include <cmath>

#include "convect/core/nested_passes.hpp"
#include "convect/proto/frame.hpp"

namespace convect::proto {
namespace {

bool finite(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }
core::Vec3 vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
void set(Vec3& out, const core::Vec3& v) {
  out.set_x(v.x);
  out.set_y(v.y);
  out.set_z(v.z);
}

}  // namespace

OpenStream open_message(const streaming::StreamOptions& o, const std::string& client_name, bool compress) {
  OpenStream m;
  m.set_protocol_version(PROTOCOL_VERSION_CURRENT);
  set(*m.mutable_bounds()->mutable_min(), o.bounds.min);
  set(*m.mutable_bounds()->mutable_max(), o.bounds.max);
  m.set_axis(static_cast<Axis>(o.axis));
  *m.mutable_parameters() = effective_parameters(o);
  m.set_client_name(client_name);
  m.set_compress(compress);
  return m;
}

streaming::StreamOptions stream_options(const OpenStream& open) {
  if (open.protocol_version() != PROTOCOL_VERSION_CURRENT)
    throw ProtocolError(UNSUPPORTED_VERSION, "protocol version " + std::to_string(open.protocol_version()) +
                                                 " is not supported (this server speaks version " +
                                                 std::to_string(PROTOCOL_VERSION_CURRENT) + ")");
  if (!open.has_bounds()) throw ProtocolError(BAD_PARAMETERS, "OpenStream has no bounding box");
  const Box& b = open.bounds();
  if (!finite(b.min()) || !finite(b.max()) || b.min().x() > b.max().x() || b.min().y() > b.max().y() ||
      b.min().z() > b.max().z())
    throw ProtocolError(BAD_PARAMETERS, "the bounding box is empty or not finite");
  const Parameters& p = open.parameters();
  if (!std::isfinite(p.pocket_ratio()) || p.pocket_ratio() < 0 || p.pocket_ratio() > 1e6)
    throw ProtocolError(BAD_PARAMETERS, "pocket_ratio must be in [0, 1e6]");
  if (p.pocket_k() > 64) throw ProtocolError(BAD_PARAMETERS, "pocket_k must be in [1, 64] (0: the default 4)");
  if (p.bubble_cells() > 100) throw ProtocolError(BAD_PARAMETERS, "bubble_cells must be in [0, 100]");
  if (p.fill_holes() > 1000) throw ProtocolError(BAD_PARAMETERS, "fill_holes must be in [0, 1000]");
  if (p.max_lag() > 1000000) throw ProtocolError(BAD_PARAMETERS, "max_lag must be in [0, 1000000] (0: exact)");
  if (p.has_horizon_depth() && !(p.horizon_depth() >= 0 && p.horizon_depth() <= 1))
    throw ProtocolError(BAD_PARAMETERS, "horizon_depth must be in [0, 1] (a fraction of the diagonal)");
  if (open.client_name().size() > 256) throw ProtocolError(BAD_PARAMETERS, "client_name is longer than 256 bytes");
  if (!Axis_IsValid(open.axis())) throw ProtocolError(BAD_PARAMETERS, "unknown axis");
  if (p.open() && p.closed()) throw ProtocolError(BAD_PARAMETERS, "open and closed exclude each other");
  streaming::StreamOptions o;
  o.bounds = {vec(b.min()), vec(b.max())};
  o.axis = static_cast<streaming::Axis>(open.axis());
  o.mode = p.raw() ? core::SurfaceMode::raw : core::SurfaceMode::surface;
  if (p.has_pocket_ratio()) o.pocket_ratio = p.pocket_ratio();
  o.pocket_k = p.pocket_k() == 0 ? 4 : static_cast<int>(p.pocket_k());
  if (p.has_max_lag()) o.max_lag = p.max_lag();
  if (p.has_horizon_depth()) o.horizon_depth = p.horizon_depth();
  if (p.has_bubble_cells()) o.bubble_cells = p.bubble_cells();
  if (p.has_fill_holes()) o.fill_holes = p.fill_holes();
  if (p.open()) o.thin_parts = core::ThinParts::convect;
  if (p.closed()) o.thin_parts = core::ThinParts::drop;
  if (p.nested()) o.nested_passes = core::kMaxNestedPasses;
  o.announce_floor = p.announce_floor();
  return o;
}

Parameters effective_parameters(const streaming::StreamOptions& o) {
  Parameters p;
  p.set_raw(o.mode == core::SurfaceMode::raw);
  p.set_pocket_ratio(o.pocket_ratio);
  p.set_pocket_k(static_cast<std::uint32_t>(o.pocket_k));
  p.set_max_lag(o.max_lag);
  p.set_horizon_depth(o.horizon_depth);
  p.set_bubble_cells(static_cast<std::uint32_t>(o.bubble_cells));
  p.set_fill_holes(static_cast<std::uint32_t>(o.fill_holes));
  p.set_open(o.thin_parts == core::ThinParts::convect);
  p.set_closed(o.thin_parts == core::ThinParts::drop);
  p.set_nested(o.nested_passes > 0);
  p.set_announce_floor(o.announce_floor);
  return p;
}

void to_message(const streaming::Patch& patch, std::uint64_t completed_sequence, Patch& out) {
  out.Clear();
  out.set_completed_sequence(completed_sequence);
  out.mutable_vertex_ids()->Reserve(static_cast<int>(patch.new_vertices.size()));
  out.mutable_vertex_coordinates()->Reserve(static_cast<int>(3 * patch.new_vertices.size()));
  for (const streaming::PatchVertex& v : patch.new_vertices) {
    out.add_vertex_ids(v.id);
    out.add_vertex_coordinates(v.position.x);
    out.add_vertex_coordinates(v.position.y);
    out.add_vertex_coordinates(v.position.z);
  }
  out.mutable_triangles()->Reserve(static_cast<int>(3 * patch.triangles.size()));
  for (const auto& t : patch.triangles)
    for (std::uint64_t id : t) out.add_triangles(id);
  for (std::uint64_t id : patch.retired) out.add_retired(id);
  out.set_announce_floor(patch.announce_floor);
  out.mutable_triangle_sheets()->Add(patch.triangle_sheets.begin(), patch.triangle_sheets.end());
  out.mutable_turned_sheets()->Add(patch.turned_sheets.begin(), patch.turned_sheets.end());
}

streaming::Patch from_message(const Patch& m) {
  if (m.vertex_coordinates_size() != 3 * m.vertex_ids_size())
    throw ProtocolError(MALFORMED, "a patch with " + std::to_string(m.vertex_ids_size()) + " vertex ids and " +
                                       std::to_string(m.vertex_coordinates_size()) + " coordinates");
  if (m.triangles_size() % 3 != 0)
    throw ProtocolError(MALFORMED, "a patch whose triangle array is not a multiple of 3");
  if (m.triangle_sheets_size() > m.triangles_size() / 3)
    throw ProtocolError(MALFORMED, "a patch with " + std::to_string(m.triangle_sheets_size()) + " sheet marks for " +
                                       std::to_string(m.triangles_size() / 3) + " triangles");
  streaming::Patch p;
  p.slices = m.completed_sequence();
  p.new_vertices.reserve(m.vertex_ids_size());
  for (int i = 0; i < m.vertex_ids_size(); ++i)
    p.new_vertices.push_back({m.vertex_ids(i),
                              {m.vertex_coordinates(3 * i), m.vertex_coordinates(3 * i + 1), m.vertex_coordinates(3 * i + 2)}});
  p.triangles.reserve(m.triangles_size() / 3);
  for (int i = 0; i < m.triangles_size(); i += 3) p.triangles.push_back({m.triangles(i), m.triangles(i + 1), m.triangles(i + 2)});
  p.retired.assign(m.retired().begin(), m.retired().end());
  p.announce_floor = m.announce_floor();
  p.triangle_sheets.assign(m.triangle_sheets().begin(), m.triangle_sheets().end());
  p.turned_sheets.assign(m.turned_sheets().begin(), m.turned_sheets().end());
  return p;
}

void to_message(const streaming::StreamStats& s, double seconds, StreamFigures& out) {
  out.set_slices(s.slices);
  out.set_points(s.points);
  out.set_duplicates_merged(s.duplicates_merged);
  out.set_triangles(s.triangles);
  out.set_vertices_held(s.vertices);
  out.set_peak_vertices(s.peak_vertices);
  out.set_evicted_vertices(s.evicted_vertices);
  out.set_forced_decisions(s.forced_decisions);
  out.set_scaffold_points(s.scaffold_points);
  out.set_forced_seals(s.forced_seals);
  out.set_lag_median(s.lag_median);
  out.set_lag_max(s.lag_max);
  out.set_memory_bytes(s.memory_bytes);
  out.set_seconds(seconds);
}

}  // namespace convect::proto
