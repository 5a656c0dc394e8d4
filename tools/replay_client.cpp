#include "replay_client.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <deque>
#include <mutex>
#include <thread>

#include "convect/proto/connection.hpp"
#include "convect/proto/patch_messages.hpp"
#include "convect/core/surface_smoothing.hpp"
#include "convect/streaming/automatic_spacing.hpp"
#include "convect/streaming/patch_writer.hpp"
#include "convect/core/stopwatch.hpp"

namespace convect::tools {
namespace {

using core::Clock;
using core::seconds_since;

core::Error server_error(const proto::Error& e) {
  std::string text = "server: " + proto::error_code_name(e.code()) + ": " + e.message();
  if (e.has_sequence()) text += " (slice " + std::to_string(e.sequence()) + ")";
  return core::Error(text);
}

/// The receiving side: patches into the writer, lag per slice, until Summary or an error.
class Receiver {
 public:
  Receiver(proto::Connection& c, streaming::PatchWriter& w, ReplayStats& s) : connection_(c), writer_(w), stats_(s) {}

  /// Slice `sent_.size()` goes out; with smoothing, its samples wait for its patch.
  void slice_sent(const std::vector<core::Vec3>* samples, double next_lower_bound) {
    std::lock_guard<std::mutex> lock(mutex_);
    sent_.push_back(Clock::now());
    if (samples) unfed_.push_back({*samples, next_lower_bound});
  }

  /// The stream's end goes out: a summary may come now.
  void finish_sent() { finish_sent_ = true; }
  /// Whether the server owes an answer: a slice's progress, or the summary.
  bool owed() { return finish_sent_ || progress_owed(); }

  void run() {
    try {
      proto::ServerMessage m;
      while (!done_) {
        if (!connection_.receive(m)) throw core::Error("the server closed the stream before its summary");
        take(m);
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = e.what();
      connection_.interrupt();  // unblocks the sender
    }
  }

  /// The failure that ended the receiving side, if any.
  std::string error() {
    std::lock_guard<std::mutex> lock(mutex_);
    return error_;
  }
  std::vector<double> lags() {
    std::lock_guard<std::mutex> lock(mutex_);
    return lags_;
  }
  /// Patches received, slices processed and the last lag, for progress.
  void progress(ReplayProgress& p) {
    std::lock_guard<std::mutex> lock(mutex_);
    p.patches_received = patches_;
    p.slices_processed = lags_.size();
    p.last_lag_s = lags_.empty() ? 0 : lags_.back();
  }

 private:
  void take(const proto::ServerMessage& m) {
    switch (m.kind_case()) {
      case proto::ServerMessage::kPatch: {
        const streaming::Patch p = proto::from_message(m.patch());
        feed_samples(p.slices);
        writer_.take(p);
        stats_.triangles += p.triangles.size();
        ++stats_.patches;
        std::lock_guard<std::mutex> lock(mutex_);
        ++patches_;
        return;
      }
      case proto::ServerMessage::kProgress: {
        std::lock_guard<std::mutex> lock(mutex_);
        if (lags_.size() < sent_.size()) lags_.push_back(seconds_since(sent_[lags_.size()]));
        return;
      }
      case proto::ServerMessage::kSummary:
        // A server reports every slice, then sums up.
        if (!finish_sent_ || progress_owed()) throw core::Error("the server sent its summary before the stream's end");
        stats_.server_peak_vertices = m.summary().figures().peak_vertices();
        stats_.server_evicted_vertices = m.summary().figures().evicted_vertices();
        stats_.server_lag_median = m.summary().figures().lag_median();
        stats_.server_lag_max = m.summary().figures().lag_max();
        stats_.server_memory_bytes = m.summary().figures().memory_bytes();
        done_ = true;
        return;
      case proto::ServerMessage::kError:
        throw server_error(m.error());
      default:
        throw core::Error("the server sent an unexpected message");
    }
  }

  /// Whether a slice sent still waits for its progress.
  bool progress_owed() {
    std::lock_guard<std::mutex> lock(mutex_);
    return lags_.size() < sent_.size();
  }

  /// The samples of slices 0 .. completed (all of them after Finish) into the writer, before
  /// the patch that follows them.
  void feed_samples(std::uint64_t completed) {
    std::vector<std::pair<std::vector<core::Vec3>, double>> due;  // taken under the lock, fed outside it
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (; !unfed_.empty() && fed_ <= completed; ++fed_) {
        due.push_back(std::move(unfed_.front()));
        unfed_.pop_front();
      }
    }
    for (const auto& [samples, bound] : due) writer_.take_samples(samples, bound);
  }

  proto::Connection& connection_;
  streaming::PatchWriter& writer_;
  ReplayStats& stats_;
  std::mutex mutex_;
  std::vector<Clock::time_point> sent_;
  std::deque<std::pair<std::vector<core::Vec3>, double>> unfed_;  // smoothing: samples sent, not yet fed
  std::uint64_t fed_ = 0;
  std::vector<double> lags_;
  std::uint64_t patches_ = 0;
  std::string error_;
  bool done_ = false;
  std::atomic<bool> finish_sent_{false};
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

}  // namespace

ReplayStats replay(const ReplayOptions& o, const core::ProgressCallback& progress) {
  ReplayStats stats;
  auto t0 = Clock::now();
  streaming::SliceSource source(slice_source_options(o.flags, o.input), progress);
  stats.prepare_seconds = seconds_since(t0);

  streaming::StreamOptions so = stream_options(o.flags);
  so.bounds = source.bounds();
  const core::MeshFormat format = o.flags.output_format ? *o.flags.output_format : core::mesh_format_for_path(o.output);
  streaming::PatchWriter writer(o.output, format, o.flags.mode == core::SurfaceMode::surface);
  // The smoothing, as `convect --stream` chooses it: the writer places the vertices from the
  // samples it sends and the floors the server gives.
  const int smooth = streaming::smoothing_neighbours(o.flags.mode, o.flags.smooth, source.spacing_decision());
  if (smooth > 0) {
    writer.smooth(so.axis, smooth, core::smoothing_radius(source.min_spacing()));
    so.announce_floor = true;
  }

  t0 = Clock::now();
  proto::Connection connection(o.address);
  connection.set_receive_timeout(o.timeout_s);
  proto::ClientMessage open;
  *open.mutable_open() = proto::open_message(so, o.client_name, o.compress);
  connection.send(open);
  proto::ServerMessage reply;
  if (!connection.receive(reply)) throw core::Error("the server at " + o.address + " closed the connection");
  if (reply.has_error()) throw server_error(reply.error());
  if (!reply.has_accepted()) throw core::Error("the server did not accept the stream");
  const std::uint32_t max_frame = reply.accepted().limits().max_frame_bytes();
  connection.set_limits(max_frame, reply.accepted().compress());

  Receiver receiver(connection, writer, stats);
  connection.set_receive_timeout(o.timeout_s, [&] { return receiver.owed(); });
  std::thread receiving([&] { receiver.run(); });
  try {
    streaming::Slice slice;
    proto::ClientMessage m;
    for (std::uint64_t sequence = 0; source.next(slice); ++sequence) {
      if (o.rate > 0) {  // a scanner's pace: this slice goes out once the previous points are due
        const auto due = t0 + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>(static_cast<double>(stats.points) / o.rate));
        std::this_thread::sleep_until(due);
      }
      if (slice.points.size() * 3 * sizeof(double) + 64 > max_frame)
        throw core::InvalidInput("a slice of " + std::to_string(slice.points.size()) +
                                 " points exceeds the server's frame limit of " + std::to_string(max_frame) +
                                 " bytes: use a smaller --slice-points");
      proto::Slice& s = *m.mutable_slice();
      s.Clear();
      s.set_sequence(sequence);
      s.set_next_lower_bound(slice.next_lower_bound);
      s.mutable_coordinates()->Reserve(static_cast<int>(3 * slice.points.size()));
      for (const core::Vec3& p : slice.points) {
        s.add_coordinates(p.x);
        s.add_coordinates(p.y);
        s.add_coordinates(p.z);
      }
      s.mutable_ids()->Add(slice.ids.begin(), slice.ids.end());
      receiver.slice_sent(smooth > 0 ? &slice.points : nullptr, slice.next_lower_bound);
      connection.send(m);
      stats.points += slice.points.size();
      ++stats.slices;
      if (o.on_progress) {
        ReplayProgress p;
        p.points_sent = source.points_read();
        p.points_total = source.total_points();
        receiver.progress(p);
        o.on_progress(p);
      }
    }
    m.mutable_finish();
    receiver.finish_sent();
    connection.send(m);
  } catch (const core::InputError&) {
    connection.interrupt();
    receiving.join();
    throw;
  } catch (const core::InvalidInput&) {
    connection.interrupt();
    receiving.join();
    throw;
  } catch (const std::exception&) {
    // A send failed: the receiving side knows why (usually an Error from the server).
    receiving.join();
    if (!receiver.error().empty()) throw core::Error(receiver.error());
    throw;
  }
  receiving.join();
  if (!receiver.error().empty()) throw core::Error(receiver.error());
  connection.close();
  stats.stream_seconds = seconds_since(t0);
  writer.finish();
  const std::vector<double> lags = receiver.lags();
  stats.lag_median_s = percentile(lags, 0.5);
  stats.lag_p99_s = percentile(lags, 0.99);
  stats.lag_max_s = lags.empty() ? 0 : *std::max_element(lags.begin(), lags.end());
  stats.bytes_sent = connection.bytes_sent();
  stats.bytes_received = connection.bytes_received();
  return stats;
}

}  // namespace convect::tools
