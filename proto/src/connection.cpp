#include "convect/proto/connection.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/write.hpp>
#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <sstream>

namespace convect::proto {

namespace asio = boost::asio;

std::pair<std::string, std::uint16_t> split_address(const std::string& address) {
  const std::size_t colon = address.rfind(':');
  unsigned port = 0;
  if (colon == std::string::npos || colon == 0) throw core::InvalidInput("'" + address + "' is not HOST:PORT");
  const char* end = address.data() + address.size();
  auto [ptr, ec] = std::from_chars(address.data() + colon + 1, end, port);
  if (ec != std::errc() || ptr != end || port > 65535) throw core::InvalidInput("'" + address + "' has no valid port");
  return {address.substr(0, colon), static_cast<std::uint16_t>(port)};
}

Connection::Connection(const std::string& address) : socket_(io_) {
  const auto [host, port] = split_address(address);
  boost::system::error_code ec;
  asio::ip::tcp::resolver resolver(io_);
  const auto endpoints = resolver.resolve(host, std::to_string(port), ec);
  if (!ec) asio::connect(socket_, endpoints, ec);
  if (ec) throw core::Error("cannot connect to " + address + ": " + ec.message());
  socket_.set_option(asio::ip::tcp::no_delay(true));
}

void Connection::send(const ClientMessage& message) {
  const std::string frame = encode_frame(message, compress_, max_frame_bytes_);
  boost::system::error_code ec;
  asio::write(socket_, asio::buffer(frame), ec);
  if (ec) throw core::Error("connection lost while sending: " + ec.message());
  bytes_sent_ += frame.size();
}

bool Connection::read_fully(void* buffer, std::size_t size, const char* where) {
  auto* bytes = static_cast<char*>(buffer);
  // Waits in steps of at most a quarter second, counting only the steps in which an answer is owed.
  const int step_ms = static_cast<int>(std::ceil(std::min(receive_timeout_s_, 0.25) * 1000));
  double silent_s = 0;
  for (std::size_t got = 0; got < size;) {
    if (receive_timeout_s_ > 0) {
      pollfd fd{socket_.native_handle(), POLLIN, 0};
      const int ready = ::poll(&fd, 1, step_ms);
      if (ready < 0 && errno != EINTR) throw core::Error(std::string("connection lost ") + where + ": " + std::strerror(errno));
      if (ready <= 0) {
        if (ready == 0 && (!awaiting_ || awaiting_())) silent_s += step_ms / 1000.0;
        if (silent_s >= receive_timeout_s_) {
          std::ostringstream s;
          s << "the server sent nothing for " << receive_timeout_s_ << " s " << where;
          throw core::Error(s.str());
        }
        continue;
      }
      silent_s = 0;
    }
    boost::system::error_code ec;
    got += socket_.read_some(asio::buffer(bytes + got, size - got), ec);
    if (ec == asio::error::eof && got == 0) return false;
    if (ec) throw core::Error(std::string("connection lost ") + where + ": " + ec.message());
  }
  return true;
}

bool Connection::receive(ServerMessage& message) {
  std::array<std::uint8_t, kHeaderBytes> header;
  if (!read_fully(header.data(), header.size(), "while receiving")) return false;
  const FrameHeader h = parse_header(header, max_frame_bytes_, compress_);
  std::string payload(h.length, '\0');
  if (h.length > 0 && !read_fully(payload.data(), payload.size(), "inside a frame"))
    throw core::Error("connection lost inside a frame: the server closed it");
  bytes_received_ += kHeaderBytes + h.length;
  decode_payload(h, payload, max_frame_bytes_, message);
  return true;
}

void Connection::shutdown_send() {
  boost::system::error_code ec;
  socket_.shutdown(asio::ip::tcp::socket::shutdown_send, ec);
}

void Connection::interrupt() {
  boost::system::error_code ec;
  socket_.shutdown(asio::ip::tcp::socket::shutdown_both, ec);
}

void Connection::close() {
  boost::system::error_code ec;
  socket_.shutdown(asio::ip::tcp::socket::shutdown_both, ec);
  socket_.close(ec);
}

}  // namespace convect::proto
