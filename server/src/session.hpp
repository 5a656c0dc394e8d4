#pragma once
// One client connection (proto/convect.proto): a stream session or a status request. All its
// state lives on its strand; engine work runs on the worker pool, one job at a time.
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/asio/thread_pool.hpp>
#include <deque>
#include <memory>
#include <optional>
#include <string>

#include "convect/proto/frame.hpp"
#include "convect/server/server.hpp"
#include "convect/streaming/stream_engine.hpp"
#include "metrics.hpp"

namespace convect::server {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, asio::thread_pool& workers, const ServerOptions& options, Metrics& metrics,
          std::uint64_t id);
  ~Session();

  /// Starts reading.
  void start();
  /// Tells the client the server is stopping and closes (posted to the strand).
  void shut_down();
  /// Closes the socket at once (posted to the strand).
  void abort();

 private:
  struct QueuedSlice {
    std::uint64_t sequence;
    std::vector<core::Vec3> points;
    std::vector<std::uint32_t> ids;
    double next_lower_bound;
  };
  /// What an engine job hands back to the strand.
  struct EngineResult {
    std::vector<std::string> frames;
    std::uint64_t triangles = 0, patches = 0, memory_bytes = 0;
    std::optional<proto::ProtocolError> error;
    std::optional<std::uint64_t> error_sequence;
    bool finished = false;
  };

  void read_header();
  void on_header(const boost::system::error_code& ec);
  void on_payload(const boost::system::error_code& ec);
  void handle(const proto::ClientMessage& m);
  void open(const proto::OpenStream& m);
  void queue_slice(const proto::Slice& m);
  bool can_read() const;
  void pump();
  void run_engine(std::optional<QueuedSlice> slice);
  EngineResult engine_step(const std::optional<QueuedSlice>& slice);
  void on_engine_done(EngineResult r);
  void send(const proto::ServerMessage& m);
  void enqueue(std::string frame);
  void write_next();
  void fail(proto::ErrorCode code, const std::string& message, std::optional<std::uint64_t> sequence = std::nullopt);
  void drain_then_close();
  void drain();
  void close();
  void log(const std::string& what) const;

  /// closing: the last frames are queued; draining: they are sent, input is read and dropped.
  enum class Phase { awaiting_open, streaming, closing, draining, closed };

  tcp::socket socket_;
  asio::strand<asio::any_io_executor> strand_;
  asio::thread_pool& workers_;
  const ServerOptions& options_;
  Metrics& metrics_;
  const std::uint64_t id_;
  std::string peer_, client_name_;
  asio::steady_timer read_timer_, write_timer_;

  Phase phase_ = Phase::awaiting_open;
  bool compress_ = false, reading_ = false, writing_ = false, engine_busy_ = false;
  bool finish_requested_ = false, finish_started_ = false, counted_ = false;
  std::array<std::uint8_t, proto::kHeaderBytes> header_{};
  proto::FrameHeader frame_;
  std::string payload_;
  std::array<char, 4096> drain_buffer_{};
  std::unique_ptr<streaming::StreamEngine> engine_;  // touched only by engine jobs once open
  std::deque<QueuedSlice> slices_;
  std::deque<std::string> outgoing_;
  std::size_t outgoing_bytes_ = 0;
  std::uint64_t next_sequence_ = 0, points_ = 0, patches_ = 0;
  std::int64_t memory_reported_ = 0;
  std::chrono::steady_clock::time_point opened_;
};

}  // namespace convect::server
