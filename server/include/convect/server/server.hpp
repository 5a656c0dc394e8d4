#pragma once
// convectd's core: a TCP server speaking the Convect protocol (proto/convect.proto). Sessions
// are independent streams, each serialized on its own strand of one io_context run by a thread
// pool; the reconstruction work of a session runs on a separate worker pool, never on the I/O
// threads. Backpressure is end to end: a session stops reading its socket while its engine queue
// is full, and stops feeding its engine while its outgoing queue to a slow client is full.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace convect::server {

struct ServerOptions {
  /// HOST:PORT to listen on; port 0 lets the system choose (see Server::port()).
  std::string listen = "127.0.0.1:7450";
  /// I/O threads, and as many engine worker threads.
  unsigned threads = 2;
  /// Sessions at once; one more is refused with SERVER_BUSY.
  unsigned max_sessions = 16;
  /// Per session: the engine's estimated memory plus its queues (MEMORY_LIMIT).
  std::uint64_t max_session_memory_bytes = std::uint64_t{4} << 30;
  /// Per session: points accepted (POINT_LIMIT).
  std::uint64_t max_points = 4294967294u;
  /// Both directions, announced at acceptance (FRAME_TOO_LARGE).
  std::uint32_t max_frame_bytes = 16u << 20;
  /// A client silent this long while the server waits for it, or not reading for this long
  /// while the server writes to it, is disconnected (IDLE_TIMEOUT when it can still hear).
  std::chrono::milliseconds idle_timeout{60000};
  /// Slices received and not yet processed; reading stops while the queue is full.
  std::size_t engine_queue_slices = 4;
  /// Bytes of frames waiting for a slow client; the engine stops while this is exceeded.
  std::size_t outgoing_queue_bytes = 64u << 20;
  /// One line per session event (opened, finished, failed); null: silent.
  std::function<void(const std::string&)> log;
};

class Server {
 public:
  /// Binds and listens. Throws core::Error naming the address when that fails.
  explicit Server(const ServerOptions& options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// The port listened on.
  std::uint16_t port() const;
  /// Serves on the I/O threads (this one included) until stop() and the last session ends.
  void run();
  /// Stops accepting and tells every session SHUTTING_DOWN; sessions that cannot be told within
  /// two seconds are closed. Safe from any thread.
  void stop();
  /// The metrics in Prometheus text format.
  std::string metrics_text() const;

 private:
  struct State;
  std::shared_ptr<State> state_;
};

}  // namespace convect::server
