#include "metrics.hpp"

#include <sstream>

namespace convect::server {

std::string Metrics::prometheus_text() const {
  std::ostringstream s;
  auto metric = [&](const char* name, const char* type, const char* help, auto value) {
    s << "# HELP convectd_" << name << ' ' << help << "\n# TYPE convectd_" << name << ' ' << type << "\nconvectd_"
      << name << ' ' << value << '\n';
  };
  const double uptime = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  metric("uptime_seconds", "gauge", "Seconds since the server started.", uptime);
  metric("sessions_active", "gauge", "Stream sessions open now.", sessions_active.load());
  metric("sessions_total", "counter", "Stream sessions accepted.", sessions_total.load());
  metric("sessions_finished_total", "counter", "Stream sessions that ended with a summary.", sessions_finished.load());
  metric("sessions_refused_total", "counter", "Streams refused at the session limit.", sessions_refused.load());
  metric("points_total", "counter", "Points received in accepted slices.", points.load());
  metric("slices_total", "counter", "Slices processed by the engines.", slices.load());
  metric("patches_total", "counter", "Patch messages sent.", patches.load());
  metric("triangles_total", "counter", "Triangles sent.", triangles.load());
  metric("received_bytes_total", "counter", "Frame bytes received.", bytes_received.load());
  metric("sent_bytes_total", "counter", "Frame bytes sent.", bytes_sent.load());
  metric("points_per_second", "gauge", "Points received per second of uptime.", uptime > 0 ? points.load() / uptime : 0.0);
  metric("engine_queue_slices", "gauge", "Slices waiting for an engine, all sessions.", engine_queue_slices.load());
  metric("outgoing_queue_bytes", "gauge", "Frame bytes waiting for slow clients, all sessions.", outgoing_queue_bytes.load());
  metric("engine_memory_bytes", "gauge", "Estimated memory of the engines, all sessions.", engine_memory_bytes.load());
  s << "# HELP convectd_errors_total Sessions ended by an error, by code.\n# TYPE convectd_errors_total counter\n";
  for (int c = 1; c < proto::ErrorCode_ARRAYSIZE; ++c)
    s << "convectd_errors_total{code=\"" << proto::ErrorCode_Name(static_cast<proto::ErrorCode>(c)) << "\"} "
      << errors[c].load() << '\n';
  return s.str();
}

}  // namespace convect::server
