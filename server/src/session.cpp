#include "session.hpp"

#include <boost/asio/bind_executor.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/write.hpp>
#include <cmath>

#include "convect/proto/patch_messages.hpp"
#include "convect/core/stopwatch.hpp"

namespace convect::server {
namespace {

using core::seconds_since;

/// `patch` cut into patches of at most `max_entries` vertices, triangles or retired ids each, in
/// an order that keeps the patch rules: vertices first, then triangles (with their sheet marks),
/// then retirements and the sheets turned.
std::vector<streaming::Patch> split(streaming::Patch patch, std::size_t max_entries) {
  const std::size_t total = patch.new_vertices.size() + patch.triangles.size() + patch.retired.size();
  if (total <= max_entries) return {std::move(patch)};
  std::vector<streaming::Patch> parts;
  auto part = [&]() -> streaming::Patch& {
    parts.emplace_back();
    parts.back().slices = patch.slices;
    return parts.back();
  };
  for (std::size_t i = 0; i < patch.new_vertices.size(); i += max_entries)
    part().new_vertices.assign(patch.new_vertices.begin() + i,
                               patch.new_vertices.begin() + std::min(patch.new_vertices.size(), i + max_entries));
  for (std::size_t i = 0; i < patch.triangles.size(); i += max_entries) {
    streaming::Patch& p = part();
    p.triangles.assign(patch.triangles.begin() + i, patch.triangles.begin() + std::min(patch.triangles.size(), i + max_entries));
    if (i < patch.triangle_sheets.size())
      p.triangle_sheets.assign(patch.triangle_sheets.begin() + i,
                               patch.triangle_sheets.begin() + std::min(patch.triangle_sheets.size(), i + max_entries));
  }
  for (std::size_t i = 0; i < patch.retired.size(); i += max_entries)
    part().retired.assign(patch.retired.begin() + i, patch.retired.begin() + std::min(patch.retired.size(), i + max_entries));
  parts.back().announce_floor = patch.announce_floor;  // the others' stay at minus infinity: more may come
  parts.back().turned_sheets = std::move(patch.turned_sheets);  // after all the triangles
  return parts;
}

}  // namespace

Session::Session(tcp::socket socket, asio::thread_pool& workers, const ServerOptions& options, Metrics& metrics,
                 std::uint64_t id)
    : socket_(std::move(socket)),
      strand_(asio::make_strand(socket_.get_executor())),
      workers_(workers),
      options_(options),
      metrics_(metrics),
      id_(id),
      read_timer_(strand_),
      write_timer_(strand_) {
  boost::system::error_code ec;
  const auto endpoint = socket_.remote_endpoint(ec);
  peer_ = ec ? "?" : endpoint.address().to_string() + ":" + std::to_string(endpoint.port());
  socket_.set_option(tcp::no_delay(true), ec);
}

Session::~Session() {
  metrics_.engine_memory_bytes -= memory_reported_;
  metrics_.engine_queue_slices -= static_cast<std::int64_t>(slices_.size());
  metrics_.outgoing_queue_bytes -= static_cast<std::int64_t>(outgoing_bytes_);
  if (counted_) --metrics_.sessions_active;
}

void Session::log(const std::string& what) const {
  if (options_.log) options_.log("session " + std::to_string(id_) + " (" + peer_ + (client_name_.empty() ? "" : ", " + client_name_) + "): " + what);
}

void Session::start() {
  asio::post(strand_, [self = shared_from_this()] { self->read_header(); });
}

void Session::shut_down() {
  asio::post(strand_, [self = shared_from_this()] { self->fail(proto::SHUTTING_DOWN, "the server is stopping"); });
}

void Session::abort() {
  asio::post(strand_, [self = shared_from_this()] { self->close(); });
}

bool Session::can_read() const {
  return (phase_ == Phase::awaiting_open || phase_ == Phase::streaming) && !reading_ && !finish_requested_ &&
         slices_.size() < options_.engine_queue_slices;
}

void Session::read_header() {
  if (!can_read()) return;
  reading_ = true;
  read_timer_.expires_after(options_.idle_timeout);
  read_timer_.async_wait(asio::bind_executor(strand_, [self = shared_from_this()](const boost::system::error_code& ec) {
    if (!ec && self->reading_)
      self->fail(proto::IDLE_TIMEOUT, "no frame for " + std::to_string(self->options_.idle_timeout.count()) + " ms");
  }));
  asio::async_read(socket_, asio::buffer(header_),
                   asio::bind_executor(strand_, [self = shared_from_this()](const boost::system::error_code& ec, std::size_t) {
                     self->on_header(ec);
                   }));
}

void Session::on_header(const boost::system::error_code& ec) {
  if (phase_ == Phase::draining) return drain();
  if (phase_ == Phase::closed || phase_ == Phase::closing) return;
  if (ec) {
    log(ec == asio::error::eof ? "the client disconnected" : "connection lost: " + ec.message());
    close();
    return;
  }
  try {
    frame_ = proto::parse_header(header_, options_.max_frame_bytes, compress_);
  } catch (const proto::ProtocolError& e) {
    fail(e.code(), e.what());
    return;
  }
  payload_.assign(frame_.length, '\0');
  asio::async_read(socket_, asio::buffer(payload_),
                   asio::bind_executor(strand_, [self = shared_from_this()](const boost::system::error_code& ec, std::size_t) {
                     self->on_payload(ec);
                   }));
}

void Session::on_payload(const boost::system::error_code& ec) {
  if (phase_ == Phase::draining) return drain();
  if (phase_ == Phase::closed || phase_ == Phase::closing) return;
  reading_ = false;
  read_timer_.cancel();
  if (ec) {
    log("the client left inside a frame: " + ec.message());
    close();
    return;
  }
  metrics_.bytes_received += proto::kHeaderBytes + payload_.size();
  proto::ClientMessage m;
  try {
    proto::decode_payload(frame_, payload_, options_.max_frame_bytes, m);
    handle(m);
  } catch (const proto::ProtocolError& e) {
    fail(e.code(), e.what());
    return;
  }
  payload_.clear();
  read_header();
}

void Session::handle(const proto::ClientMessage& m) {
  using K = proto::ClientMessage::KindCase;
  const bool open_phase = phase_ == Phase::awaiting_open;
  switch (m.kind_case()) {
    case K::kStatus: {
      if (!open_phase) throw proto::ProtocolError(proto::MALFORMED, "StatusRequest inside a stream");
      proto::ServerMessage reply;
      reply.mutable_status()->set_prometheus_text(metrics_.prometheus_text());
      reply.mutable_status()->set_sessions(static_cast<std::uint32_t>(metrics_.sessions_active.load()));
      send(reply);
      phase_ = Phase::closing;
      return;
    }
    case K::kOpen:
      if (!open_phase) throw proto::ProtocolError(proto::MALFORMED, "a second OpenStream");
      open(m.open());
      return;
    case K::kSlice:
      if (open_phase) throw proto::ProtocolError(proto::MALFORMED, "a Slice before OpenStream");
      queue_slice(m.slice());
      return;
    case K::kFinish:
      if (open_phase) throw proto::ProtocolError(proto::MALFORMED, "Finish before OpenStream");
      finish_requested_ = true;
      pump();
      return;
    case K::kCancel:
      log("cancelled by the client: " + m.cancel().reason());
      close();
      return;
    case K::KIND_NOT_SET:
      break;
  }
  throw proto::ProtocolError(proto::MALFORMED, "an empty or unknown client message");
}

void Session::open(const proto::OpenStream& m) {
  const streaming::StreamOptions o = proto::stream_options(m);
  // A stream takes its slot when it opens (a status request takes none); the increment is
  // checked after the fact, so that two opening at once cannot both pass.
  if (++metrics_.sessions_active > static_cast<std::int64_t>(options_.max_sessions)) {
    --metrics_.sessions_active;
    ++metrics_.sessions_refused;
    throw proto::ProtocolError(proto::SERVER_BUSY, "the server has reached its limit of " +
                                                       std::to_string(options_.max_sessions) + " sessions; try again later");
  }
  counted_ = true;
  try {
    engine_ = std::make_unique<streaming::StreamEngine>(o);
  } catch (const core::Error& e) {
    throw proto::ProtocolError(proto::BAD_PARAMETERS, e.what());
  }
  client_name_ = m.client_name();
  compress_ = m.compress();
  phase_ = Phase::streaming;
  opened_ = std::chrono::steady_clock::now();
  ++metrics_.sessions_total;
  proto::ServerMessage reply;
  proto::Accepted& a = *reply.mutable_accepted();
  a.set_session_id(id_);
  *a.mutable_parameters() = proto::effective_parameters(o);
  a.mutable_limits()->set_max_frame_bytes(options_.max_frame_bytes);
  a.mutable_limits()->set_max_points(options_.max_points);
  a.mutable_limits()->set_max_memory_bytes(options_.max_session_memory_bytes);
  a.mutable_limits()->set_idle_timeout_ms(static_cast<std::uint32_t>(options_.idle_timeout.count()));
  a.set_compress(compress_);
  // Accepted itself goes out uncompressed: the client learns from it that compression is on.
  enqueue(proto::encode_frame(reply, false, options_.max_frame_bytes));
  log("opened");
}

void Session::queue_slice(const proto::Slice& m) {
  if (finish_requested_) throw proto::ProtocolError(proto::MALFORMED, "a Slice after Finish");
  if (m.sequence() != next_sequence_) {
    fail(proto::OUT_OF_ORDER, "slice " + std::to_string(m.sequence()) + " arrived where slice " +
                                  std::to_string(next_sequence_) + " was expected",
         m.sequence());
    return;
  }
  if (m.coordinates_size() % 3 != 0) {
    fail(proto::MALFORMED, "slice coordinates are not a multiple of 3", m.sequence());
    return;
  }
  const std::size_t n = static_cast<std::size_t>(m.coordinates_size()) / 3;
  if (m.ids_size() != 0 && static_cast<std::size_t>(m.ids_size()) != n) {
    fail(proto::MALFORMED, std::to_string(m.ids_size()) + " ids for " + std::to_string(n) + " points", m.sequence());
    return;
  }
  if (points_ + n > options_.max_points) {
    fail(proto::POINT_LIMIT, "the session limit of " + std::to_string(options_.max_points) + " points is exceeded",
         m.sequence());
    return;
  }
  QueuedSlice s{m.sequence(), {}, {m.ids().begin(), m.ids().end()}, m.next_lower_bound()};
  s.points.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    s.points.push_back({m.coordinates(3 * i), m.coordinates(3 * i + 1), m.coordinates(3 * i + 2)});
  points_ += n;
  metrics_.points += n;
  ++next_sequence_;
  slices_.push_back(std::move(s));
  ++metrics_.engine_queue_slices;
  pump();
}

void Session::pump() {
  if (phase_ != Phase::streaming || engine_busy_) return;
  if (outgoing_bytes_ >= options_.outgoing_queue_bytes) return;  // resumed by write completion
  if (!slices_.empty()) {
    QueuedSlice s = std::move(slices_.front());
    slices_.pop_front();
    --metrics_.engine_queue_slices;
    run_engine(std::move(s));
    read_header();  // the queue has room again
  } else if (finish_requested_ && !finish_started_) {
    finish_started_ = true;
    run_engine(std::nullopt);
  }
}

void Session::run_engine(std::optional<QueuedSlice> slice) {
  engine_busy_ = true;
  asio::post(workers_, [self = shared_from_this(), slice = std::move(slice)]() mutable {
    EngineResult r = self->engine_step(slice);
    asio::post(self->strand_, [self, r = std::move(r)]() mutable { self->on_engine_done(std::move(r)); });
  });
}

Session::EngineResult Session::engine_step(const std::optional<QueuedSlice>& slice) {
  // On a worker thread: only the engine and immutable options are touched here.
  EngineResult r;
  try {
    streaming::Patch patch = slice ? engine_->add_slice(slice->points, slice->next_lower_bound,
                                                        slice->ids.empty() ? nullptr : &slice->ids)
                                   : engine_->finish();
    const std::uint64_t sequence = slice ? slice->sequence : next_sequence_;
    const streaming::StreamStats stats = engine_->stats();
    r.memory_bytes = stats.memory_bytes;
    const std::size_t max_entries = std::max<std::size_t>(1, options_.max_frame_bytes / 64);
    proto::ServerMessage m;
    for (streaming::Patch& part : split(std::move(patch), max_entries)) {
      r.triangles += part.triangles.size();
      ++r.patches;
      proto::to_message(part, sequence, *m.mutable_patch());
      r.frames.push_back(proto::encode_frame(m, compress_, options_.max_frame_bytes));
    }
    if (slice) {
      proto::to_message(stats, seconds_since(opened_), *m.mutable_progress()->mutable_figures());
    } else {
      proto::to_message(stats, seconds_since(opened_), *m.mutable_summary()->mutable_figures());
      m.mutable_summary()->set_patches(patches_ + r.patches);
      r.finished = true;
    }
    r.frames.push_back(proto::encode_frame(m, compress_, options_.max_frame_bytes));
  } catch (const streaming::SliceError& e) {
    r.error = proto::ProtocolError(proto::BAD_SLICE, e.what());
    if (slice) r.error_sequence = slice->sequence;
  } catch (const core::InvalidInput& e) {
    r.error = proto::ProtocolError(proto::BAD_SLICE, e.what());
  } catch (const std::exception& e) {
    r.error = proto::ProtocolError(proto::INTERNAL, e.what());
  }
  return r;
}

void Session::on_engine_done(EngineResult r) {
  engine_busy_ = false;
  if (phase_ != Phase::streaming) return;
  if (r.error) {
    fail(r.error->code(), r.error->what(), r.error_sequence);
    return;
  }
  metrics_.engine_memory_bytes += static_cast<std::int64_t>(r.memory_bytes) - memory_reported_;
  memory_reported_ = static_cast<std::int64_t>(r.memory_bytes);
  ++metrics_.slices;
  metrics_.patches += r.patches;
  metrics_.triangles += r.triangles;
  patches_ += r.patches;
  for (std::string& f : r.frames) enqueue(std::move(f));
  if (r.finished) {
    ++metrics_.sessions_finished;
    log("finished: " + std::to_string(points_) + " points, " + std::to_string(patches_) + " patches");
    phase_ = Phase::closing;
    return;
  }
  std::size_t queued_bytes = outgoing_bytes_;
  for (const QueuedSlice& s : slices_) queued_bytes += s.points.size() * sizeof(core::Vec3);
  if (r.memory_bytes + queued_bytes > options_.max_session_memory_bytes) {
    fail(proto::MEMORY_LIMIT, "the session needs about " + std::to_string((r.memory_bytes + queued_bytes) >> 20) +
                                  " MB, above its limit of " + std::to_string(options_.max_session_memory_bytes >> 20) + " MB");
    return;
  }
  pump();
}

void Session::send(const proto::ServerMessage& m) { enqueue(proto::encode_frame(m, compress_, options_.max_frame_bytes)); }

void Session::enqueue(std::string frame) {
  if (phase_ == Phase::closed) return;
  outgoing_bytes_ += frame.size();
  metrics_.outgoing_queue_bytes += static_cast<std::int64_t>(frame.size());
  outgoing_.push_back(std::move(frame));
  write_next();
}

void Session::write_next() {
  if (writing_ || phase_ == Phase::closed) return;
  if (outgoing_.empty()) {
    if (phase_ == Phase::closing) drain_then_close();  // everything said
    return;
  }
  writing_ = true;
  write_timer_.expires_after(options_.idle_timeout);
  write_timer_.async_wait(asio::bind_executor(strand_, [self = shared_from_this()](const boost::system::error_code& ec) {
    if (!ec && self->writing_) {
      self->log("the client has not read for " + std::to_string(self->options_.idle_timeout.count()) + " ms");
      ++self->metrics_.errors[proto::IDLE_TIMEOUT];
      self->close();
    }
  }));
  asio::async_write(socket_, asio::buffer(outgoing_.front()),
                    asio::bind_executor(strand_, [self = shared_from_this()](const boost::system::error_code& ec, std::size_t n) {
                      self->writing_ = false;
                      self->write_timer_.cancel();
                      if (self->phase_ == Phase::closed) return;
                      if (ec) {
                        self->log("connection lost while writing: " + ec.message());
                        self->close();
                        return;
                      }
                      self->metrics_.bytes_sent += n;
                      self->outgoing_bytes_ -= self->outgoing_.front().size();
                      self->metrics_.outgoing_queue_bytes -= static_cast<std::int64_t>(self->outgoing_.front().size());
                      self->outgoing_.pop_front();
                      self->write_next();
                      self->pump();
                    }));
}

void Session::fail(proto::ErrorCode code, const std::string& message, std::optional<std::uint64_t> sequence) {
  if (phase_ == Phase::closing || phase_ == Phase::draining || phase_ == Phase::closed) return;
  ++metrics_.errors[code];
  log(proto::error_code_name(code) + ": " + message);
  phase_ = Phase::closing;
  // Frames not yet started are dropped: the error is the last thing the client hears.
  while (outgoing_.size() > (writing_ ? 1u : 0u)) {
    outgoing_bytes_ -= outgoing_.back().size();
    metrics_.outgoing_queue_bytes -= static_cast<std::int64_t>(outgoing_.back().size());
    outgoing_.pop_back();
  }
  metrics_.engine_queue_slices -= static_cast<std::int64_t>(slices_.size());
  slices_.clear();
  proto::ServerMessage m;
  proto::Error& e = *m.mutable_error();
  e.set_code(code);
  e.set_message(message);
  e.set_has_sequence(sequence.has_value());
  if (sequence) e.set_sequence(*sequence);
  enqueue(proto::encode_frame(m, compress_, options_.max_frame_bytes));
}

void Session::drain_then_close() {
  // Closing a socket with unread input makes the kernel send a reset, which can destroy the
  // last frames before the client reads them: stop sending, read and drop what the client
  // still sends until it closes (it has then read everything), or for the idle timeout.
  phase_ = Phase::draining;
  boost::system::error_code ec;
  socket_.shutdown(tcp::socket::shutdown_send, ec);
  read_timer_.expires_after(options_.idle_timeout);
  read_timer_.async_wait(asio::bind_executor(strand_, [self = shared_from_this()](const boost::system::error_code& e) {
    if (!e) self->close();
  }));
  if (!reading_) drain();  // otherwise the pending read comes back to drain()
}

void Session::drain() {
  if (phase_ != Phase::draining) return;
  reading_ = true;
  socket_.async_read_some(asio::buffer(drain_buffer_),
                          asio::bind_executor(strand_, [self = shared_from_this()](const boost::system::error_code& ec, std::size_t) {
                            if (ec) return self->close();
                            self->drain();
                          }));
}

void Session::close() {
  if (phase_ == Phase::closed) return;
  phase_ = Phase::closed;
  read_timer_.cancel();
  write_timer_.cancel();
  boost::system::error_code ec;
  socket_.shutdown(tcp::socket::shutdown_both, ec);
  socket_.close(ec);
}

}  // namespace convect::server
