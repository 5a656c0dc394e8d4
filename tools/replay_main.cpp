// `convect-replay`: plays a point file to convectd as a scanner would, and writes the mesh that
// comes back (see --help).
#include <csignal>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "convect/proto/connection.hpp"
#include "process_memory.hpp"
#include "progress_printer.hpp"
#include "replay_client.hpp"

namespace {

using namespace convect;

std::string help_text() {
  return std::string(R"(usage: convect-replay --connect HOST:PORT INPUT OUTPUT [flags]
       convect-replay --status HOST:PORT

Replays the points of INPUT to a convectd server slice by slice along the sweep axis, as a
scanner would (an INPUT not sorted along the axis is first sorted out of core), receives the
surface patches concurrently, and writes them to OUTPUT. The result equals
`convect INPUT OUTPUT --stream` with the same slicing and parameters, triangle for triangle.
With --status, prints the server's metrics (Prometheus text) instead.

flags:
  --connect HOST:PORT   the server
  --rate P              send at most P points per second (default: as fast as the server
                        accepts them)
  --compress            zstd-compress frames in both directions
  --timeout S           give up when the server sends nothing for S seconds (default 600:
                        a slice's patches, or its progress, come sooner than that)
  --name NAME           the client name the server logs (default convect-replay)
  --stats FILE.json     write figures: points, slices, patches, triangles, bytes, lag between a
                        slice sent and its processing reported (median, 99th percentile, max),
                        time, throughput
  --quiet               no progress on stderr
  --help                this text
)") + tools::reconstruction_flags_help() +
         tools::regime_flags_help() + tools::slicing_flags_help() + R"(
Exit code 0 on success; 1 with "error: ..." on stderr (the input, the connection, or an error
from the server with its code); 2 for a malformed command line.
)";
}

struct Command {
  tools::ReplayOptions replay;
  std::string status_address, stats_path;
  bool quiet = false, help = false;
};

Command parse(int argc, char** argv) {
  Command c;
  std::vector<std::string> positional;
  tools::Arguments args(argc, argv);
  while (args.next()) {
    if (tools::parse_shared_flag(args, c.replay.flags)) continue;
    const std::string arg = args.current();
    if (arg == "--help" || arg == "-h") {
      c.help = true;
    } else if (arg == "--connect") {
      c.replay.address = args.value();
    } else if (arg == "--status") {
      c.status_address = args.value();
    } else if (arg == "--rate") {
      c.replay.rate = args.number(1);
    } else if (arg == "--compress") {
      c.replay.compress = true;
    } else if (arg == "--timeout") {
      c.replay.timeout_s = args.number(0.001);
    } else if (arg == "--name") {
      c.replay.client_name = args.value();
    } else if (arg == "--stats") {
      c.stats_path = args.value();
    } else if (arg == "--quiet" || arg == "-q") {
      c.quiet = true;
    } else if (arg.size() > 1 && arg[0] == '-') {
      throw tools::UsageError("unknown flag " + arg + " (see --help)");
    } else {
      positional.push_back(arg);
    }
  }
  if (c.help || !c.status_address.empty()) return c;
  if (c.replay.address.empty()) throw tools::UsageError("--connect HOST:PORT is required (see --help)");
  try {
    proto::split_address(c.replay.address);
  } catch (const core::InvalidInput& e) {
    throw tools::UsageError(std::string("--connect: ") + e.what());
  }
  if (positional.size() != 2) throw tools::UsageError("expected INPUT and OUTPUT (see --help)");
  tools::check_shared_flags(c.replay.flags);
  c.replay.input = positional[0];
  c.replay.output = positional[1];
  tools::check_paths(c.replay.input, c.replay.output, c.stats_path);
  return c;
}

int print_status(const std::string& address) {
  proto::Connection connection(address);
  proto::ClientMessage request;
  request.mutable_status();
  connection.send(request);
  proto::ServerMessage reply;
  if (!connection.receive(reply) || !reply.has_status()) throw core::Error("the server sent no status");
  std::fputs(reply.status().prometheus_text().c_str(), stdout);
  return 0;
}

void write_stats(const std::string& path, const tools::ReplayStats& s) {
  std::ostringstream j;
  const double throughput = s.stream_seconds > 0 ? static_cast<double>(s.points) / s.stream_seconds : 0;
  j << "{\n  \"points\": " << s.points << ",\n  \"slices\": " << s.slices << ",\n  \"patches\": " << s.patches
    << ",\n  \"triangles\": " << s.triangles << ",\n  \"bytes_sent\": " << s.bytes_sent
    << ",\n  \"bytes_received\": " << s.bytes_received << ",\n  \"server_peak_vertices\": " << s.server_peak_vertices
    << ",\n  \"server_evicted_vertices\": " << s.server_evicted_vertices
    << ",\n  \"server_lag_slices\": {\"median\": " << s.server_lag_median << ", \"max\": " << s.server_lag_max << "}"
    << ",\n  \"server_memory_bytes\": " << s.server_memory_bytes << ",\n  \"lag_seconds\": {\"median\": "
    << s.lag_median_s << ", \"p99\": " << s.lag_p99_s << ", \"max\": " << s.lag_max_s
    << "},\n  \"seconds\": {\"prepare\": " << s.prepare_seconds << ", \"stream\": " << s.stream_seconds
    << "},\n  \"points_per_second\": " << throughput << ",\n  \"peak_rss_bytes\": " << tools::peak_rss_bytes() << "\n}\n";
  std::ofstream(path, std::ios::trunc) << j.str();
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGPIPE, SIG_IGN);  // a vanished server is reported as an error, not a signal
  Command c;
  try {
    c = parse(argc, argv);
  } catch (const tools::UsageError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  if (c.help) {
    std::fputs(help_text().c_str(), stdout);
    return 0;
  }
  return tools::run_reporting_errors([&] {
    if (!c.status_address.empty()) return print_status(c.status_address);
    tools::check_output_folder(c.replay.output);
    tools::ProgressPrinter progress(!c.quiet);
    c.replay.on_progress = [&](const tools::ReplayProgress& p) {
      char detail[128];
      std::snprintf(detail, sizeof detail, " sent; %llu patches back, %llu slices done, lag %.2f s",
                    static_cast<unsigned long long>(p.patches_received),
                    static_cast<unsigned long long>(p.slices_processed), p.last_lag_s);
      progress.report({"replay", p.points_sent, p.points_total}, "points", detail);
    };
    const tools::ReplayStats s = tools::replay(c.replay, [&](const core::Progress& p) { progress.report(p, "bytes"); });
    progress.end_line();
    if (!c.stats_path.empty()) write_stats(c.stats_path, s);
    if (!c.quiet)
      std::fprintf(stderr, "%s: %llu points in %llu slices -> %llu triangles in %llu patches, %.2f s; lag median %.3f s, p99 %.3f s\n",
                   c.replay.output.c_str(), static_cast<unsigned long long>(s.points),
                   static_cast<unsigned long long>(s.slices), static_cast<unsigned long long>(s.triangles),
                   static_cast<unsigned long long>(s.patches), s.stream_seconds, s.lag_median_s, s.lag_p99_s);
    return 0;
  });
}
