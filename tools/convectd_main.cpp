// `convectd`: the Convect reconstruction server (see --help and proto/convect.proto).
#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <mutex>
#include <thread>

#include "arguments.hpp"
#include "convect/server/server.hpp"

namespace {

using namespace convect;

const char* kHelp = R"(usage: convectd [flags]

Serves streaming surface reconstruction over TCP (protocol: proto/convect.proto). A client opens
a stream with its bounding box and sweep axis, sends slices of points, and receives surface
patches as soon as they are certain. Stops cleanly on SIGINT or SIGTERM: open sessions are told
SHUTTING_DOWN.

flags:
  --listen HOST:PORT         address to listen on (default 127.0.0.1:7450; port 0: any free
                             port); the line "convectd listening on HOST:PORT" goes to stdout
  --threads N                I/O threads, and as many reconstruction threads (default 2)
  --max-sessions N           stream sessions at once; more get SERVER_BUSY (default 16)
  --max-session-memory MB    estimated memory per session, engine and queues; above it the
                             session ends with MEMORY_LIMIT (default 4096)
  --max-points N             points per session; more end it with POINT_LIMIT (default 4294967294)
  --max-frame-bytes B        largest frame either side may send (default 16777216)
  --idle-timeout SECONDS     a client silent, or not reading, this long is disconnected
                             (default 60)
  --quiet                    no session log on stderr
  --help                     this text
)";

server::ServerOptions parse(int argc, char** argv, bool& help, bool& quiet) {
  server::ServerOptions o;
  tools::Arguments args(argc, argv);
  while (args.next()) {
    const std::string arg = args.current();
    if (arg == "--help" || arg == "-h") {
      help = true;
    } else if (arg == "--quiet" || arg == "-q") {
      quiet = true;
    } else if (arg == "--listen") {
      o.listen = args.value();
    } else if (arg == "--threads") {
      o.threads = static_cast<unsigned>(args.whole_number(1, 256));
    } else if (arg == "--max-sessions") {
      o.max_sessions = static_cast<unsigned>(args.whole_number(1, 1000000));
    } else if (arg == "--max-session-memory") {
      o.max_session_memory_bytes = static_cast<std::uint64_t>(args.whole_number(1, 1000000000)) << 20;
    } else if (arg == "--max-points") {
      o.max_points = static_cast<std::uint64_t>(args.whole_number(1, 4294967294u));
    } else if (arg == "--max-frame-bytes") {
      o.max_frame_bytes = static_cast<std::uint32_t>(args.whole_number(1024, 1u << 30));
    } else if (arg == "--idle-timeout") {
      const double s = args.number(0.001);
      o.idle_timeout = std::chrono::milliseconds(static_cast<long long>(s * 1000));
    } else {
      throw tools::UsageError("unknown argument " + arg + " (see --help)");
    }
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGPIPE, SIG_IGN);  // a vanished client ends its session, not the server
  bool help = false, quiet = false;
  server::ServerOptions options;
  try {
    options = parse(argc, argv, help, quiet);
  } catch (const tools::UsageError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  if (help) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  static std::mutex log_mutex;
  if (!quiet)
    options.log = [](const std::string& line) {
      std::lock_guard<std::mutex> lock(log_mutex);
      std::fprintf(stderr, "convectd: %s\n", line.c_str());
    };
  try {
    server::Server server(options);
    // Signals are caught on a context of their own, so that stopping never waits for a
    // server thread to be free.
    boost::asio::io_context signals_io;
    boost::asio::signal_set signals(signals_io, SIGINT, SIGTERM);
    signals.async_wait([&](const boost::system::error_code& ec, int) {
      if (!ec) server.stop();
    });
    std::thread signal_thread([&] { signals_io.run(); });
    const std::string host = options.listen.substr(0, options.listen.rfind(':'));
    std::printf("convectd listening on %s:%u\n", host.c_str(), static_cast<unsigned>(server.port()));
    std::fflush(stdout);
    server.run();
    signals_io.stop();
    signal_thread.join();
    if (!quiet) std::fprintf(stderr, "convectd: stopped\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
