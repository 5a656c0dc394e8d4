#pragma once
// A blocking frame connection over TCP, for clients (convect-replay, tests): one thread may
// send while another receives.
#include <cstdint>
#include <functional>
#include <string>

#include <boost/asio/ip/tcp.hpp>

#include "convect/proto/frame.hpp"

namespace convect::proto {

class Connection {
 public:
  /// Connects to "host:port". Throws core::Error naming the address when that fails.
  explicit Connection(const std::string& address);

  /// Sends one message. Throws core::Error when the connection is broken.
  void send(const ClientMessage& message);
  /// Receives one message; false when the server closed the connection cleanly between frames.
  /// Throws ProtocolError for a bad frame, core::Error for a broken connection.
  bool receive(ServerMessage& message);

  /// From Accepted: the frame limit and whether frames may be compressed.
  void set_limits(std::uint32_t max_frame_bytes, bool compress) {
    max_frame_bytes_ = max_frame_bytes;
    compress_ = compress;
  }
  /// A receive that hears nothing for `seconds` (> 0) while `awaiting()` holds (always, when
  /// none is given) throws core::Error; 0 waits forever. The silence counts only while the peer
  /// owes an answer: a client sending at a scanner's slow pace owes the server nothing between
  /// slices. `awaiting` is called from the receiving thread.
  void set_receive_timeout(double seconds, std::function<bool()> awaiting = {}) {
    receive_timeout_s_ = seconds;
    awaiting_ = std::move(awaiting);
  }
  /// Half-closes: no more sends.
  void shutdown_send();
  /// Shuts both directions down, so that a send or receive blocked in another thread returns
  /// with an error; the socket stays open until close().
  void interrupt();
  void close();
  boost::asio::ip::tcp::socket& socket() { return socket_; }

  std::uint64_t bytes_sent() const { return bytes_sent_; }
  std::uint64_t bytes_received() const { return bytes_received_; }

 private:
  boost::asio::io_context io_;
  boost::asio::ip::tcp::socket socket_;
  std::uint32_t max_frame_bytes_ = kDefaultMaxFrameBytes;
  bool compress_ = false;
  std::uint64_t bytes_sent_ = 0, bytes_received_ = 0;
  double receive_timeout_s_ = 0;
  std::function<bool()> awaiting_;

  /// Fills `buffer` from the socket; false at a clean end of the stream before its first byte.
  bool read_fully(void* buffer, std::size_t size, const char* where);
};

/// Splits "host:port"; throws core::InvalidInput naming the text when it is not of that form.
std::pair<std::string, std::uint16_t> split_address(const std::string& address);

}  // namespace convect::proto
