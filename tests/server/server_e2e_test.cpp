// End-to-end tests of convectd and convect-replay: real server processes on 127.0.0.1, real
// clients (convect-replay and raw protocol sessions), results compared with `convect --stream`
// on the same input triangle for triangle, every malformed input followed by a good session.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <random>
#include <regex>
#include <thread>

#include "convect/core/bubbles.hpp"
#include "convect/core/reconstruct.hpp"
#include "convect/proto/connection.hpp"
#include "convect/streaming/stream_types.hpp"
#include "core/engine/test_points.hpp"
#include "server_test_support.hpp"

namespace convect::server_test {
namespace {

using test::random_on_sphere;
using test::random_on_torus;

std::string dataset_path(const std::string& name) { return std::string(CONVECT_DATASETS_DIR) + "/" + name; }

/// The number after `"key": ` in a JSON text.
std::optional<std::uint64_t> json_number(const std::string& text, const std::string& key) {
  std::smatch m;
  if (std::regex_search(text, m, std::regex("\"" + key + "\"\\s*:\\s*([0-9]+)"))) return std::stoull(m[1].str());
  return std::nullopt;
}

std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

/// The reconstruction flags of a replay command line, without the flags `convect` does not know.
std::vector<std::string> local_flags(const std::vector<std::string>& replay_flags) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < replay_flags.size(); ++i) {
    if (replay_flags[i] == "--compress") continue;
    if (replay_flags[i] == "--rate" || replay_flags[i] == "--name") {
      ++i;
      continue;
    }
    out.push_back(replay_flags[i]);
  }
  return out;
}

/// A small sorted stream and its `convect --stream` result, made once: the "good session" that
/// proves a server still serves.
struct SmallStream {
  TempDir dir;
  SortedInput input;
  std::vector<proto::ClientMessage> slices;
  TriangleSet expected;
};

const SmallStream& small_stream() {
  static const std::unique_ptr<SmallStream> s = [] {
    auto p = std::make_unique<SmallStream>();
    p->input = sorted_input(p->dir, "small.xyz", random_on_torus(1500, 7));
    p->slices = slices_of(p->input, 200);
    p->expected = local_stream(p->dir, p->input.path, {"--slice-points", "200"});
    return p;
  }();
  return *s;
}

/// A good raw session on `address`: complete, and its triangles equal convect --stream's.
::testing::AssertionResult serves(const std::string& address) {
  const SmallStream& s = small_stream();
  const SessionResult r = run_session(address, open_message(s.input.box), s.slices);
  if (!r.complete()) return ::testing::AssertionFailure() << "the server no longer serves: " << r.complete().message();
  const auto same = same_triangles(r.triangles, s.expected);
  if (!same) return ::testing::AssertionFailure() << "the good session's result differs: " << same.message();
  return ::testing::AssertionSuccess();
}

// The box and slices of the malformed-input tests: points in [-1, 1]^3 sorted along z.
const proto::Box kBox = make_box(-1, -1, -1, 1, 1, 1);
const std::vector<Vec3> kSlice0 = {{0, 0, -0.9}, {0.5, 0, -0.8}, {0, 0.5, -0.7}, {0.5, 0.5, -0.6}};
constexpr double kBound0 = -0.6;
const std::vector<Vec3> kSlice1 = {{-0.5, 0, -0.5}, {0, -0.5, -0.4}, {0.2, 0.3, -0.3}};
constexpr double kBound1 = -0.3;

std::string header_bytes(std::uint32_t length, std::uint8_t flags) {
  std::string h(proto::kHeaderBytes, '\0');
  for (int i = 0; i < 4; ++i) h[static_cast<std::size_t>(i)] = static_cast<char>((length >> (8 * i)) & 0xff);
  h[4] = static_cast<char>(flags);
  return h;
}

std::string plain_frame(const proto::ClientMessage& m) { return proto::encode_frame(m, false, 1u << 30); }

/// Sends raw bytes on a fresh connection and returns how it ended.
Ending send_raw(const std::string& address, const std::string& bytes, bool shutdown_after = false) {
  FrameClient c(address);
  EXPECT_TRUE(c.send_bytes(bytes)) << c.send_problem();
  if (shutdown_after) c.shutdown_send();
  return receive_until_end(c);
}

/// Opens a stream on kBox, sends `messages` after Accepted, and returns how the session ended.
Ending after_open(const std::string& address, const std::vector<proto::ClientMessage>& messages,
                  const proto::ClientMessage& open = open_message(kBox)) {
  auto c = open_session(address, open);
  for (const auto& m : messages) EXPECT_TRUE(c->send(m)) << c->send_problem();
  return receive_until_end(*c);
}

::testing::AssertionResult at_sequence(const Ending& e, std::uint64_t sequence) {
  if (!e.error) return ::testing::AssertionFailure() << "no Error; " << e.describe();
  if (!e.error->has_sequence()) return ::testing::AssertionFailure() << "the Error names no slice; " << e.describe();
  if (e.error->sequence() != sequence)
    return ::testing::AssertionFailure() << "the Error names slice " << e.error->sequence() << ", expected "
                                         << sequence << "; " << e.describe();
  return ::testing::AssertionSuccess();
}

/// The value of an unlabelled metric in Prometheus text.
std::optional<double> metric_value(const std::string& text, const std::string& name) {
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line))
    if (line.rfind(name + " ", 0) == 0) return std::stod(line.substr(name.size() + 1));
  return std::nullopt;
}

/// Status.sessions of an idle server, as a status connection sees it (the least of a few looks:
/// a status connection just closed may still be counted for a moment).
std::uint32_t idle_sessions(const std::string& address) {
  std::uint32_t least = std::numeric_limits<std::uint32_t>::max();
  for (int i = 0; i < 3; ++i) {
    std::string problem;
    const auto status = query_status(address, &problem);
    EXPECT_TRUE(status.has_value()) << problem;
    if (status) least = std::min(least, status->sessions());
    std::this_thread::sleep_for(milliseconds(20));
  }
  return least;
}

/// Waits until Status.sessions is at most `n`; the last value seen.
std::uint32_t wait_for_sessions_at_most(const std::string& address, std::uint32_t n, milliseconds timeout = kWait) {
  std::uint32_t last = std::numeric_limits<std::uint32_t>::max();
  const auto deadline = Clock::now() + timeout;
  do {
    std::string problem;
    const auto status = query_status(address, &problem);
    EXPECT_TRUE(status.has_value()) << problem;
    if (!status) return last;
    last = status->sessions();
    if (last <= n) return last;
    std::this_thread::sleep_for(milliseconds(20));
  } while (Clock::now() < deadline);
  return last;
}

/// Waits until the server has accepted more than `before` stream sessions in all
/// (convectd_sessions_total), or `p` has ended; true in the first case.
bool wait_for_accepted_sessions(const std::string& address, double before, Process& p) {
  const auto deadline = Clock::now() + kWait;
  while (Clock::now() < deadline && p.running()) {
    std::string problem;
    const auto status = query_status(address, &problem);
    EXPECT_TRUE(status.has_value()) << problem;
    if (!status) return false;
    const auto total = metric_value(status->prometheus_text(), "convectd_sessions_total");
    EXPECT_TRUE(total.has_value()) << "no convectd_sessions_total in\n" << status->prometheus_text();
    if (!total) return false;
    if (*total > before) return true;
    std::this_thread::sleep_for(milliseconds(10));
  }
  return false;
}

double sessions_total(const std::string& address) {
  std::string problem;
  const auto status = query_status(address, &problem);
  EXPECT_TRUE(status.has_value()) << problem;
  if (!status) return 0;
  return metric_value(status->prometheus_text(), "convectd_sessions_total").value_or(0);
}

/// A fixture with a running `convectd --listen 127.0.0.1:0 --threads 2`, stopped with SIGTERM at
/// the end, which must then exit 0.
class Convectd : public ::testing::Test {
 protected:
  void SetUp() override { server_ = std::make_unique<Server>(dir_); }
  void TearDown() override {
    if (!server_) return;
    std::string how;
    const int code = server_->stop(SIGTERM, &how);
    EXPECT_EQ(code, 0) << "convectd after SIGTERM: " << how << "\nits log:\n" << server_->log();
  }
  const std::string& address() const { return server_->address(); }

  RunResult replay(const std::string& input, const std::string& output, const std::vector<std::string>& flags) {
    return run_tool(dir_, "convect-replay", concat({"--connect", address(), input, output}, flags));
  }

  TempDir dir_;
  std::unique_ptr<Server> server_;
};

// ---------------------------------------------------------------------------------------------
// Results equal the local stream.

TEST_F(Convectd, ReplayOutputEqualsLocalStream) {
  const std::string blobby = dataset_path("blobby.xyz");
  const std::string torus = write_xyz(dir_, "torus.xyz", random_on_torus(3000, 1, 1.0, 0.35, 0.002));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {blobby, "--slice-points 300"},  // thinned and smoothed by default: the smoothing in the client
      {blobby, "--smooth 0 --slice-points 300"},
      {dataset_path("sphere_20k.xyz"), "--smooth 24 --slice-points 3000 --compress"},
      {blobby, "--raw --pocket-ratio 2 --slice-points 1000"},
      {torus, "--axis x --slice-thickness 0.1"},
      {torus, "--compress --raw --slice-points 250 --name compressed-torus"},
      {torus, "--exact --slice-points 200"},
      {torus, "--max-lag 3 --axis y --slice-points 150"},
      {torus, "--horizon-depth 0.4 --axis x --slice-points 100"},
  };
  for (const auto& [input, flag_text] : cases) {
    SCOPED_TRACE(input + " " + flag_text);
    const std::vector<std::string> flags = split_words(flag_text);
    const std::string out = dir_.file("replay_" + std::to_string(unique_number()) + ".ply");
    const std::string stats = dir_.file("stats_" + std::to_string(unique_number()) + ".json");
    const RunResult r = replay(input, out, concat(flags, {"--stats", stats, "--quiet"}));
    ASSERT_EQ(r.exit_code, 0) << describe(r) << "\nserver log:\n" << server_->log();
    EXPECT_TRUE(r.err.empty()) << "--quiet printed: " << r.err;
    const TriangleSet got = triangles_of_mesh(out);
    EXPECT_TRUE(same_triangles(got, local_stream(dir_, input, local_flags(flags))));
    const std::string json = slurp(stats);
    const auto triangles = json_number(json, "triangles");
    ASSERT_TRUE(triangles.has_value()) << "no \"triangles\" in the --stats file: " << json;
    EXPECT_EQ(*triangles, got.size()) << json;
  }
}

TEST_F(Convectd, NestedSessionsAddTheInnerSurface) {
  // Parameters.nested: the server streams the nested pass too, as `convect --stream --nested`.
  std::vector<Vec3> points = random_on_sphere(2500, 7, 1.0);
  const std::vector<Vec3> inner = random_on_sphere(700, 8, 0.5);
  points.insert(points.end(), inner.begin(), inner.end());
  const std::string spheres = write_xyz(dir_, "spheres.xyz", points);
  std::vector<TriangleSet> got;
  for (const std::vector<std::string>& flags : {std::vector<std::string>{"--slice-points", "400"},
                                                std::vector<std::string>{"--slice-points", "400", "--nested"}}) {
    const std::string out = dir_.file("replay_" + std::to_string(unique_number()) + ".ply");
    const RunResult r = replay(spheres, out, concat(flags, {"--quiet"}));
    ASSERT_EQ(r.exit_code, 0) << describe(r) << "\nserver log:\n" << server_->log();
    got.push_back(triangles_of_mesh(out));
    EXPECT_TRUE(same_triangles(got.back(), local_stream(dir_, spheres, local_flags(flags))));
  }
  EXPECT_GT(got[1].size(), got[0].size() + 1000) << "no inner surface";
}

TEST_F(Convectd, EightConcurrentReplaysEachEqualLocalStream) {
  struct Client {
    std::string input;
    std::vector<std::string> flags;
    std::string output;
    std::unique_ptr<Process> process;
  };
  std::vector<Client> clients;
  auto add = [&](const std::string& input, const std::string& flags) {
    clients.push_back({input, split_words(flags), dir_.file("c" + std::to_string(clients.size()) + ".ply"), nullptr});
  };
  add(write_xyz(dir_, "t1.xyz", random_on_torus(2500, 11)), "--slice-points 100");
  add(write_xyz(dir_, "t2.xyz", random_on_torus(4000, 12, 1.0, 0.3, 0.003)), "--slice-points 777 --raw");
  add(write_xyz(dir_, "s1.xyz", random_on_sphere(3000, 21)), "--slice-thickness 0.05 --axis y");
  add(write_xyz(dir_, "s2.xyz", random_on_sphere(2000, 22, 3.0)), "--slice-points 1500 --compress");
  add(dataset_path("blobby.xyz"), "--slice-points 250 --pocket-ratio 2");
  add(dataset_path("triceratops.off"), "--slice-points 400 --axis x");
  add(dataset_path("mech-holes-shark.off"), "--slice-points 333 --open");
  add(dataset_path("kitten.xyz"), "--slice-points 600 --raw --compress");
  for (std::size_t i = 0; i < clients.size(); ++i) {
    Client& c = clients[i];
    c.process = start_tool(dir_, "convect-replay",
                           concat({"--connect", address(), c.input, c.output, "--quiet", "--name",
                                   "client-" + std::to_string(i)},
                                  c.flags));
  }
  for (Client& c : clients) {
    SCOPED_TRACE(c.process->command());
    ASSERT_TRUE(c.process->wait_for(milliseconds(120000)));
    ASSERT_EQ(c.process->exit_code(), 0) << c.process->describe() << "\nstderr: " << c.process->err()
                                         << "\nserver log:\n" << server_->log();
  }
  for (Client& c : clients) {
    SCOPED_TRACE(c.process->command());
    EXPECT_TRUE(same_triangles(triangles_of_mesh(c.output), local_stream(dir_, c.input, local_flags(c.flags))));
  }
}

TEST_F(Convectd, RawSessionsEqualLocalStreamAndAreConsistent) {
  struct Case {
    proto::Axis axis;
    bool raw;
    double pocket_ratio;
    bool compress;
    std::size_t slice_points;
  };
  const std::vector<Case> cases = {{proto::AXIS_Z, false, 0, false, 100},
                                   {proto::AXIS_Y, true, 2, false, 333},
                                   {proto::AXIS_X, false, 0, true, 50},
                                   {proto::AXIS_Z, true, 0, true, 5000}};
  const std::vector<Vec3> points = random_on_torus(3000, 3, 1.0, 0.35, 0.002);
  for (const Case& k : cases) {
    const std::string axis = k.axis == proto::AXIS_X ? "x" : k.axis == proto::AXIS_Y ? "y" : "z";
    SCOPED_TRACE("axis " + axis + (k.raw ? " raw" : "") + " pocket " + std::to_string(k.pocket_ratio) +
                 (k.compress ? " compressed" : "") + " slices of " + std::to_string(k.slice_points));
    const SortedInput in = sorted_input(dir_, "sorted_" + axis + ".xyz", points, k.axis);
    SessionOptions o;
    o.compress = k.compress;
    const SessionResult r =
        run_session(address(), open_message(in.box, k.axis, k.raw, k.pocket_ratio), slices_of(in, k.slice_points), o);
    ASSERT_TRUE(r.complete());
    std::vector<std::string> flags{"--axis", axis, "--slice-points", std::to_string(k.slice_points)};
    if (k.raw) flags.push_back("--raw");
    flags = concat(flags, {"--pocket-ratio", std::to_string(k.pocket_ratio)});
    EXPECT_TRUE(same_triangles(r.triangles, local_stream(dir_, in.path, flags)));
    // Accepted tells the parameters in effect, defaults filled in.
    EXPECT_EQ(r.accepted->parameters().raw(), k.raw);
    EXPECT_EQ(r.accepted->parameters().pocket_ratio(), k.pocket_ratio);
    EXPECT_EQ(r.accepted->parameters().pocket_k(), 4u);
    EXPECT_EQ(r.accepted->parameters().max_lag(), 2u);  // bounded by default
    EXPECT_EQ(r.accepted->parameters().horizon_depth(), streaming::kDefaultHorizonDepth);
    EXPECT_EQ(r.accepted->parameters().bubble_cells(), core::kDefaultBubbleCells);
    EXPECT_GT(r.accepted->limits().max_frame_bytes(), 0u);
    EXPECT_EQ(r.accepted->compress(), k.compress);
    const std::uint64_t n = (points.size() + k.slice_points - 1) / k.slice_points;
    EXPECT_TRUE(r.summary->figures().slices() == n || r.summary->figures().slices() == n + 1)
        << "Summary.figures.slices = " << r.summary->figures().slices() << " for " << n << " slices";
    // The emission lag: no triangle comes before its points or after the end.
    EXPECT_LE(r.summary->figures().lag_median(), r.summary->figures().lag_max());
    EXPECT_LT(r.summary->figures().lag_max(), r.summary->figures().slices());
  }
  // Parameters left out take the defaults of `convect`.
  const SortedInput in = sorted_input(dir_, "sorted_default.xyz", points, proto::AXIS_Z);
  proto::ClientMessage open = open_message(in.box);
  open.mutable_open()->mutable_parameters()->clear_pocket_ratio();
  open.mutable_open()->mutable_parameters()->clear_bubble_cells();
  const SessionResult r = run_session(address(), open, slices_of(in, 500), {});
  ASSERT_TRUE(r.complete());
  EXPECT_EQ(r.accepted->parameters().pocket_ratio(), core::kDefaultPocketRatio);
  EXPECT_EQ(r.accepted->parameters().bubble_cells(), core::kDefaultBubbleCells);
  EXPECT_FALSE(r.accepted->parameters().open());
  EXPECT_TRUE(same_triangles(r.triangles, local_stream(dir_, in.path, {"--axis", "z", "--slice-points", "500"})));
}

TEST_F(Convectd, SliceIdsMakeTheResultThatOfTheFileOrder) {
  // An unsorted file, sent sorted with each point's file position as its id: the result is that of
  // `convect --stream` on the unsorted file (which sorts it out of core the same way).
  const std::vector<Vec3> points = random_on_torus(2500, 9, 1.0, 0.35, 0.002);
  const std::string path = write_xyz(dir_, "unsorted.xyz", points);
  std::vector<std::uint32_t> order(points.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return points[a].z < points[b].z; });
  const SortedInput sorted = sorted_input(dir_, "sorted.xyz", points);
  std::vector<proto::ClientMessage> slices;
  for (std::size_t at = 0; at < order.size(); at += 300) {
    std::vector<Vec3> chunk;
    for (std::size_t i = at; i < std::min(order.size(), at + 300); ++i) chunk.push_back(points[order[i]]);
    proto::ClientMessage m = slice_message(slices.size(), chunk, chunk.back().z);
    for (std::size_t i = at; i < std::min(order.size(), at + 300); ++i) m.mutable_slice()->add_ids(order[i]);
    slices.push_back(m);
  }
  const SessionResult r = run_session(address(), open_message(sorted.box), slices);
  ASSERT_TRUE(r.complete());
  EXPECT_TRUE(same_triangles(r.triangles, local_stream(dir_, path, {"--slice-points", "300"})));
}

TEST_F(Convectd, BadSliceIdsEndTheSession) {
  const auto slice1_with_ids = [] {
    proto::ClientMessage m = slice_message(1, kSlice1, kBound1);
    for (const std::uint32_t id : {100u, 101u, 102u}) m.mutable_slice()->add_ids(id);
    return m;
  };
  {  // Fewer ids than points.
    proto::ClientMessage m = slice_message(0, kSlice0, kBound0);
    m.mutable_slice()->add_ids(7);
    const Ending e = after_open(address(), {m});
    ASSERT_TRUE(e.error.has_value()) << e.describe();
    EXPECT_TRUE(e.error->code() == proto::MALFORMED || e.error->code() == proto::BAD_SLICE) << e.describe();
    EXPECT_TRUE(at_sequence(e, 0));
  }
  // Ids that are not distinct, and the reserved id 2^32 - 1: the stream must be refused (a
  // session that goes on makes patches with ambiguous vertices).
  for (const std::vector<std::uint32_t>& ids : {std::vector<std::uint32_t>{3, 5, 3, 8},
                                                std::vector<std::uint32_t>{0, 1, 2, 0xffffffffu}}) {
    SCOPED_TRACE("ids " + std::to_string(ids[0]) + " " + std::to_string(ids[1]) + " " + std::to_string(ids[2]) + " " +
                 std::to_string(ids[3]));
    proto::ClientMessage m = slice_message(0, kSlice0, kBound0);
    for (const std::uint32_t id : ids) m.mutable_slice()->add_ids(id);
    const SessionResult r = run_session(address(), open_message(kBox), {m, slice1_with_ids()});
    EXPECT_TRUE(r.error.has_value()) << "accepted: " << r.describe();
    if (r.error) {
      EXPECT_TRUE(r.error->code() == proto::BAD_SLICE || r.error->code() == proto::MALFORMED) << r.describe();
    }
  }
  EXPECT_TRUE(serves(address()));
}

TEST_F(Convectd, SessionsHaveDistinctIds) {
  const SmallStream& s = small_stream();
  const SessionResult a = run_session(address(), open_message(s.input.box), s.slices);
  const SessionResult b = run_session(address(), open_message(s.input.box), s.slices);
  ASSERT_TRUE(a.complete());
  ASSERT_TRUE(b.complete());
  EXPECT_NE(a.accepted->session_id(), b.accepted->session_id());
  EXPECT_TRUE(same_triangles(a.triangles, b.triangles));
}

TEST_F(Convectd, HalfCloseAfterFinishStillGetsTheWholeResult) {
  const SmallStream& s = small_stream();
  SessionOptions o;
  o.half_close_after_finish = true;
  const SessionResult r = run_session(address(), open_message(s.input.box), s.slices, o);
  ASSERT_TRUE(r.complete());
  EXPECT_TRUE(same_triangles(r.triangles, s.expected));
}

TEST_F(Convectd, ProtoConnectionLibrarySession) {
  const SmallStream& s = small_stream();
  proto::Connection c(address());
  c.send(open_message(s.input.box));
  const int fd = c.socket().native_handle();
  auto readable = [fd] {
    pollfd p{fd, POLLIN, 0};
    return ::poll(&p, 1, static_cast<int>(kWait.count())) > 0;
  };
  proto::ServerMessage m;
  ASSERT_TRUE(readable());
  ASSERT_TRUE(c.receive(m));
  ASSERT_TRUE(m.has_accepted()) << describe(m);
  c.set_limits(m.accepted().limits().max_frame_bytes(), m.accepted().compress());
  for (const auto& slice : s.slices) c.send(slice);
  c.send(finish_message());
  PatchAssembler assembler(s.slices.size());
  SessionResult r;
  for (;;) {
    ASSERT_TRUE(readable()) << "nothing from the server for " << kWait.count() << " ms";
    if (!c.receive(m)) break;
    if (m.has_patch()) assembler.add(m.patch(), r);
    if (m.has_summary()) r.summary = m.summary();
    ASSERT_FALSE(m.has_error()) << describe(m);
  }
  EXPECT_TRUE(r.problems.empty()) << r.describe();
  ASSERT_TRUE(r.summary.has_value());
  EXPECT_EQ(r.summary->figures().triangles(), r.triangles_received);
  EXPECT_TRUE(same_triangles(r.triangles, s.expected));
  EXPECT_GT(c.bytes_received(), 0u);
}

// ---------------------------------------------------------------------------------------------
// Malformed input: each ends its session, and the server goes on serving.

TEST_F(Convectd, GarbagePayloadIsMalformed) {
  EXPECT_TRUE(ended_with_error(send_raw(address(), header_bytes(16, 0) + std::string(16, '\xff')), proto::MALFORMED));
  EXPECT_TRUE(serves(address()));
}

TEST_F(Convectd, GarbageBytesEndTheConnection) {
  std::mt19937 rng(5);
  std::string noise(4096, '\0');
  for (char& ch : noise) ch = static_cast<char>(rng() & 0xff);
  for (const std::string& garbage : {std::string("GET / HTTP/1.1\r\nHost: localhost\r\n\r\n"), noise}) {
    const Ending e = send_raw(address(), garbage, true);
    EXPECT_TRUE(e.end == Received::closed || e.end == Received::reset) << e.describe();
    for (const auto& m : e.messages)
      EXPECT_TRUE(m.has_error() && (m.error().code() == proto::MALFORMED || m.error().code() == proto::FRAME_TOO_LARGE))
          << e.describe();
    EXPECT_LE(e.messages.size(), 1u) << e.describe();
    EXPECT_TRUE(serves(address()));
  }
}

TEST_F(Convectd, UnknownFlagBitsAreMalformed) {
  const std::string payload = plain_frame(open_message(kBox)).substr(proto::kHeaderBytes);
  const auto length = static_cast<std::uint32_t>(payload.size());
  for (const std::uint8_t flags : {std::uint8_t{0x02}, std::uint8_t{0x80}, std::uint8_t{0x03}}) {
    SCOPED_TRACE("flags " + std::to_string(flags));
    EXPECT_TRUE(ended_with_error(send_raw(address(), header_bytes(length, flags) + payload), proto::MALFORMED));
  }
  EXPECT_TRUE(serves(address()));
}

TEST_F(Convectd, CompressionThatWasNotNegotiatedIsMalformed) {
  // A compressed OpenStream: nothing was negotiated yet.
  EXPECT_TRUE(ended_with_error(send_raw(address(), proto::encode_frame(open_message(kBox), true, 1u << 30)),
                               proto::MALFORMED));
  // A compressed slice in a session opened without compression.
  {
    auto c = open_session(address(), open_message(kBox));
    ASSERT_TRUE(c->send_bytes(proto::encode_frame(slice_message(0, kSlice0, kBound0), true, 1u << 30)));
    EXPECT_TRUE(ended_with_error(receive_until_end(*c), proto::MALFORMED));
  }
  EXPECT_TRUE(serves(address()));
}

TEST_F(Convectd, MessageWithoutKindIsMalformed) {
  EXPECT_TRUE(ended_with_error(send_raw(address(), header_bytes(0, 0)), proto::MALFORMED));
  EXPECT_TRUE(ended_with_error(after_open(address(), {proto::ClientMessage()}), proto::MALFORMED));
  EXPECT_TRUE(serves(address()));
}

TEST_F(Convectd, TruncatedFramesThenDisconnect) {
  {  // Half a header.
    FrameClient c(address());
    ASSERT_TRUE(c.send_bytes(header_bytes(100, 0).substr(0, 3)));
  }
  {  // A header promising 100 bytes, 10 sent.
    FrameClient c(address());
    ASSERT_TRUE(c.send_bytes(header_bytes(100, 0) + std::string(10, '\x08')));
  }
  {  // The first half of a slice inside an open session.
    auto c = open_session(address(), open_message(kBox));
    const std::string frame = plain_frame(slice_message(0, kSlice0, kBound0));
    ASSERT_TRUE(c->send_bytes(frame.substr(0, frame.size() / 2)));
  }
  {  // The same, and the server must end the connection when the client half-closes.
    auto c = open_session(address(), open_message(kBox));
    const std::string frame = plain_frame(slice_message(0, kSlice0, kBound0));
    ASSERT_TRUE(c->send_bytes(frame.substr(0, frame.size() / 2)));
    c->shutdown_send();
    const Ending e = receive_until_end(*c);
    EXPECT_TRUE(e.end == Received::closed || e.end == Received::reset) << e.describe();
    for (const auto& m : e.messages) EXPECT_FALSE(m.has_summary()) << e.describe();
  }
  EXPECT_TRUE(serves(address()));
}

TEST_F(Convectd, UnsupportedProtocolVersion) {
  for (const std::uint32_t version : {0u, 2u, 1000u}) {
    SCOPED_TRACE("protocol_version " + std::to_string(version));
    proto::ClientMessage open = open_message(kBox);
    open.mutable_open()->set_protocol_version(version);
    EXPECT_TRUE(ended_with_error(send_raw(address(), plain_frame(open)), proto::UNSUPPORTED_VERSION));
  }
  EXPECT_TRUE(serves(address()));
}

TEST_F(Convectd, OversizedFrameLength) {
  // Before Accepted the limit is the default 16 MiB; the server must not wait for the payload.
  for (const std::uint32_t length : {proto::kDefaultMaxFrameBytes + 1, 0xffffffffu}) {
    SCOPED_TRACE("length " + std::to_string(length));
    EXPECT_TRUE(ended_with_error(send_raw(address(), header_bytes(length, 0)), proto::FRAME_TOO_LARGE));
  }
  // After Accepted, the announced limit.
  proto::Accepted accepted;
  auto c = open_session(address(), open_message(kBox), &accepted);
  ASSERT_GT(accepted.limits().max_frame_bytes(), 0u);
  ASSERT_TRUE(c->send_bytes(header_bytes(accepted.limits().max_frame_bytes() + 1, 0)));
  EXPECT_TRUE(ended_with_error(receive_until_end(*c), proto::FRAME_TOO_LARGE));
  EXPECT_TRUE(serves(address()));
}

TEST_F(Convectd, SlicesOutOfOrder) {
  {  // A gap.
    const Ending e = after_open(address(), {slice_message(0, kSlice0, kBound0), slice_message(2, kSlice1, kBound1)});
    EXPECT_TRUE(ended_with_error(e, proto::OUT_OF_ORDER));
    EXPECT_TRUE(at_sequence(e, 2));
  }
  {  // Not starting at 0.
    const Ending e = after_open(address(), {slice_message(1, kSlice0, kBound0)});
    EXPECT_TRUE(ended_with_error(e, proto::OUT_OF_ORDER));
    EXPECT_TRUE(at_sequence(e, 1));
  }
  {  // A repeated sequence number.
    const Ending e = after_open(address(), {slice_message(0, kSlice0, kBound0), slice_message(0, kSlice1, kBound1)});
    EXPECT_TRUE(ended_with_error(e, proto::OUT_OF_ORDER));
    EXPECT_TRUE(at_sequence(e, 0));
  }
  EXPECT_TRUE(serves(address()));
}

TEST_F(Convectd, PointOutsideTheBoxIsABadSlice) {
  for (const Vec3& outside : {Vec3{1.5, 0, -0.2}, Vec3{0, -1.01, -0.2}, Vec3{0, 0, 1.2}}) {
    std::vector<Vec3> slice = kSlice1;
    slice.push_back(outside);
    const Ending e = after_open(address(), {slice_message(0, kSlice0, kBound0), slice_message(1, slice, kBound1)});
    EXPECT_TRUE(ended_with_error(e, proto::BAD_SLICE));
    EXPECT_TRUE(at_sequence(e, 1));
  }
  EXPECT_TRUE(serves(address()));
}

TEST_F(Convectd, NonFiniteCoordinateIsABadSlice) {
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()}) {
    std::vector<Vec3> slice = kSlice0;
    slice[1].y = bad;
    const Ending e = after_open(address(), {slice_message(0, slice, kBound0)});
    EXPECT_TRUE(ended_with_error(e, proto::BAD_SLICE));
    EXPECT_TRUE(at_sequence(e, 0));
  }
  EXPECT_TRUE(serves(address()));
}

TEST_F(Convectd, CoordinateCountNotAMultipleOfThree) {
  proto::ClientMessage slice = slice_message(0, kSlice0, kBound0);
  slice.mutable_slice()->add_coordinates(0.25);
  const Ending e = after_open(address(), {slice});
  ASSERT_TRUE(e.error.has_value()) << e.describe();
  EXPECT_TRUE(e.error->code() == proto::BAD_SLICE || e.error->code() == proto::MALFORMED) << e.describe();
  EXPECT_TRUE(e.end == Received::closed || e.end == Received::reset) << e.describe();
  EXPECT_TRUE(serves(address()));
}

TEST_F(Convectd, PointBelowThePreviousBoundIsABadSlice) {
  std::vector<Vec3> slice = kSlice1;
  slice.push_back({0, 0, kBound0 - 0.1});
  const Ending e = after_open(address(), {slice_message(0, kSlice0, kBound0), slice_message(1, slice, kBound1)});
  EXPECT_TRUE(ended_with_error(e, proto::BAD_SLICE));
  EXPECT_TRUE(at_sequence(e, 1));
  EXPECT_TRUE(serves(address()));
}

TEST_F(Convectd, BadBoundIsABadSlice) {
  {  // A promise below the previous one.
    const Ending e =
        after_open(address(), {slice_message(0, kSlice0, kBound0), slice_message(1, kSlice1, kBound0 - 0.2)});
    EXPECT_TRUE(ended_with_error(e, proto::BAD_SLICE));
    EXPECT_TRUE(at_sequence(e, 1));
  }
  {  // A promise that is not a number.
    const Ending e = after_open(address(), {slice_message(0, kSlice0, std::numeric_limits<double>::quiet_NaN())});
    EXPECT_TRUE(ended_with_error(e, proto::BAD_SLICE));
    EXPECT_TRUE(at_sequence(e, 0));
  }
  EXPECT_TRUE(serves(address()));
}

TEST_F(Convectd, EmptyOrNonFiniteBoxIsBadParameters) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (const proto::Box& box : {make_box(1, -1, -1, -1, 1, 1), make_box(-1, -1, 1, 1, 1, 0.5),
                                make_box(nan, -1, -1, 1, 1, 1), make_box(-1, -1, -1, 1, inf, 1)}) {
    SCOPED_TRACE(box.ShortDebugString());
    EXPECT_TRUE(ended_with_error(send_raw(address(), plain_frame(open_message(box))), proto::BAD_PARAMETERS));
  }
  EXPECT_TRUE(serves(address()));
}

TEST_F(Convectd, ParametersOutOfRangeAreBadParameters) {
  const std::vector<std::pair<double, std::uint32_t>> bad = {
      {-1, 0}, {2e6, 0}, {std::numeric_limits<double>::quiet_NaN(), 0}, {0, 65}, {1, 1000}};
  for (const auto& [ratio, k] : bad) {
    SCOPED_TRACE("pocket_ratio " + std::to_string(ratio) + " pocket_k " + std::to_string(k));
    proto::ClientMessage open = open_message(kBox);
    open.mutable_open()->mutable_parameters()->set_pocket_ratio(ratio);
    open.mutable_open()->mutable_parameters()->set_pocket_k(k);
    EXPECT_TRUE(ended_with_error(send_raw(address(), plain_frame(open)), proto::BAD_PARAMETERS));
  }
  {  // A horizon beyond the range.
    proto::ClientMessage open = open_message(kBox);
    open.mutable_open()->mutable_parameters()->set_max_lag(2000000);
    EXPECT_TRUE(ended_with_error(send_raw(address(), plain_frame(open)), proto::BAD_PARAMETERS));
  }
  for (double depth : {-0.5, 2.0}) {  // A horizon depth beyond the range.
    proto::ClientMessage open = open_message(kBox);
    open.mutable_open()->mutable_parameters()->set_horizon_depth(depth);
    EXPECT_TRUE(ended_with_error(send_raw(address(), plain_frame(open)), proto::BAD_PARAMETERS)) << depth;
  }
  {  // A bubble size beyond the range.
    proto::ClientMessage open = open_message(kBox);
    open.mutable_open()->mutable_parameters()->set_bubble_cells(101);
    EXPECT_TRUE(ended_with_error(send_raw(address(), plain_frame(open)), proto::BAD_PARAMETERS));
  }
  {  // Thin sheets both all kept and all dropped.
    proto::ClientMessage open = open_message(kBox);
    open.mutable_open()->mutable_parameters()->set_open(true);
    open.mutable_open()->mutable_parameters()->set_closed(true);
    EXPECT_TRUE(ended_with_error(send_raw(address(), plain_frame(open)), proto::BAD_PARAMETERS));
  }
  {  // A client name over 256 bytes.
    proto::ClientMessage open = open_message(kBox);
    open.mutable_open()->set_client_name(std::string(300, 'n'));
    const Ending e = send_raw(address(), plain_frame(open));
    ASSERT_TRUE(e.error.has_value()) << e.describe();
    EXPECT_TRUE(e.error->code() == proto::BAD_PARAMETERS || e.error->code() == proto::MALFORMED) << e.describe();
  }
  EXPECT_TRUE(serves(address()));
}

TEST_F(Convectd, MessagesOutOfPlaceAreMalformed) {
  // Before OpenStream: a slice, a finish.
  EXPECT_TRUE(ended_with_error(send_raw(address(), plain_frame(slice_message(0, kSlice0, kBound0))), proto::MALFORMED));
  EXPECT_TRUE(ended_with_error(send_raw(address(), plain_frame(finish_message())), proto::MALFORMED));
  // Inside a session: a second OpenStream, a StatusRequest.
  EXPECT_TRUE(ended_with_error(after_open(address(), {slice_message(0, kSlice0, kBound0), open_message(kBox)}),
                               proto::MALFORMED));
  proto::ClientMessage status;
  status.mutable_status();
  EXPECT_TRUE(ended_with_error(after_open(address(), {status}), proto::MALFORMED));
  EXPECT_TRUE(serves(address()));
}

TEST_F(Convectd, ClientsVanishingMidStream) {
  const SmallStream& s = small_stream();
  const std::uint32_t baseline = idle_sessions(address());
  {  // Closes right after OpenStream, before reading Accepted.
    FrameClient c(address());
    ASSERT_TRUE(c.send(open_message(s.input.box)));
  }
  {  // Closes (FIN) after some slices, nothing read.
    auto c = open_session(address(), open_message(s.input.box));
    for (std::size_t i = 0; i < 3; ++i) ASSERT_TRUE(c->send(s.slices[i]));
  }
  {  // Resets (RST) after some slices.
    auto c = open_session(address(), open_message(s.input.box));
    for (std::size_t i = 0; i < 4; ++i) ASSERT_TRUE(c->send(s.slices[i]));
    proto::ServerMessage m;
    c->receive(m, milliseconds(200));  // perhaps a patch
    c->abort();
  }
  {  // Connects and disconnects without a byte.
    FrameClient c(address());
  }
  EXPECT_TRUE(serves(address()));
  // The vanished sessions end on the server: none stays counted.
  EXPECT_LE(wait_for_sessions_at_most(address(), baseline), baseline);
}

TEST_F(Convectd, CancelEndsTheSessionWithoutSummary) {
  const SmallStream& s = small_stream();
  proto::ClientMessage cancel;
  cancel.mutable_cancel()->set_reason("operator pressed stop");
  auto c = open_session(address(), open_message(s.input.box));
  for (std::size_t i = 0; i < 3; ++i) ASSERT_TRUE(c->send(s.slices[i]));
  ASSERT_TRUE(c->send(cancel));
  const Ending e = receive_until_end(*c);
  EXPECT_EQ(e.end, Received::closed) << e.describe();
  for (const auto& m : e.messages) {
    EXPECT_FALSE(m.has_summary()) << e.describe();
    EXPECT_FALSE(m.has_error()) << e.describe();
  }
  EXPECT_TRUE(serves(address()));
}

TEST_F(Convectd, StreamsTheEngineCannotFinishEndWithAnError) {
  // No point at all, and coplanar points: the engine cannot reconstruct; the session ends with an
  // Error (the code is not fixed by the protocol), the server survives.
  const std::vector<Vec3> flat = {{0, 0, 0}, {0.5, 0, 0}, {0, 0.5, 0}, {0.5, 0.5, 0}, {0.2, 0.7, 0}};
  for (const auto& messages : {std::vector<proto::ClientMessage>{finish_message()},
                               std::vector<proto::ClientMessage>{slice_message(0, flat, 0), finish_message()}}) {
    const Ending e = after_open(address(), messages);
    ASSERT_TRUE(e.error.has_value()) << e.describe();
    EXPECT_NE(e.error->code(), proto::ERROR_UNSPECIFIED) << e.describe();
    EXPECT_FALSE(e.error->message().empty()) << e.describe();
    EXPECT_TRUE(e.end == Received::closed || e.end == Received::reset) << e.describe();
    for (const auto& m : e.messages) EXPECT_FALSE(m.has_summary()) << e.describe();
  }
  EXPECT_TRUE(serves(address()));
}

// ---------------------------------------------------------------------------------------------
// A slow reader.

TEST_F(Convectd, SlowReaderGetsTheCompleteResult) {
  const SortedInput in = sorted_input(dir_, "slow.xyz", random_on_torus(5000, 31, 1.0, 0.35, 0.002));
  const auto slices = slices_of(in, 25);
  SessionOptions o;
  o.delay_before_reading = milliseconds(1000);  // everything is sent and processed before the first read
  o.delay_per_message = milliseconds(2);
  o.slow_messages = 200;
  o.receive_buffer = 4096;
  const SessionResult r = run_session(address(), open_message(in.box), slices, o);
  ASSERT_TRUE(r.complete()) << "\nserver log:\n" << server_->log();
  EXPECT_TRUE(same_triangles(r.triangles, local_stream(dir_, in.path, {"--slice-points", "25"})));
}

// ---------------------------------------------------------------------------------------------
// Replay processes that die or fail.

TEST_F(Convectd, ReplayKilledMidStreamThenTheServerServes) {
  const std::uint32_t baseline = idle_sessions(address());
  const double accepted_before = sessions_total(address());
  const std::string input = write_xyz(dir_, "big.xyz", random_on_torus(6000, 41));
  const std::string output = dir_.file("killed.ply");
  auto p = start_tool(dir_, "convect-replay",
                      {"--connect", address(), input, output, "--slice-points", "100", "--rate", "2000", "--quiet"});
  // Once its stream is accepted, it streams for about 3 s: kill it then.
  ASSERT_TRUE(wait_for_accepted_sessions(address(), accepted_before, *p))
      << "the replay's stream was never accepted; replay " << p->describe() << ": " << p->err();
  ASSERT_TRUE(p->running()) << "the replay ended before it could be killed: " << p->describe();
  std::this_thread::sleep_for(milliseconds(200));  // some slices on the way
  p->signal(SIGKILL);
  ASSERT_TRUE(p->wait_for(kWait));
  EXPECT_EQ(p->term_signal(), SIGKILL) << p->describe();
  EXPECT_FALSE(std::filesystem::exists(output));
  EXPECT_TRUE(serves(address()));
  // Its session ends on the server.
  EXPECT_LE(wait_for_sessions_at_most(address(), baseline), baseline);
}

/// A listener on 127.0.0.1 that accepts one client and then plays `act` on its socket.
class FakeServer {
 public:
  explicit FakeServer(std::function<void(int)> act) {
    listener_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::bind(listener_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(listener_, 1) != 0)
      throw std::runtime_error("cannot listen");
    socklen_t len = sizeof a;
    ::getsockname(listener_, reinterpret_cast<sockaddr*>(&a), &len);
    address_ = "127.0.0.1:" + std::to_string(ntohs(a.sin_port));
    thread_ = std::thread([this, act] {
      const int client = ::accept(listener_, nullptr, nullptr);
      if (client < 0) return;
      act(client);
      char sink[4096];
      while (::read(client, sink, sizeof sink) > 0) {
      }  // until the client goes
      ::close(client);
    });
  }
  ~FakeServer() {
    thread_.join();
    ::close(listener_);
  }
  const std::string& address() const { return address_; }

 private:
  int listener_ = -1;
  std::string address_;
  std::thread thread_;
};

/// Replays a small dataset to `server` with `flags`: it must fail with `message`, writing nothing.
void expect_replay_fails(const FakeServer& server, const std::vector<std::string>& flags, const std::string& message) {
  TempDir dir;
  const std::string output = dir.file("never.ply");
  std::vector<std::string> args{"--connect", server.address(), "--quiet", dataset_path("blobby.xyz"), output};
  args.insert(args.end(), flags.begin(), flags.end());
  const RunResult r = run_tool(dir, "convect-replay", args);
  EXPECT_EQ(r.exit_code, 1) << describe(r);
  EXPECT_NE(r.err.find(message), std::string::npos) << describe(r);
  EXPECT_FALSE(std::filesystem::exists(output));
}

TEST(ReplayAgainstAFakeServer, ASilentServerTimesOut) {
  // It accepts the connection and never answers: the replay gives up after --timeout.
  FakeServer server([](int) {});
  expect_replay_fails(server, {"--timeout", "0.5"}, "the server sent nothing for 0.5 s");
}

TEST(ReplayAgainstAFakeServer, ASummaryBeforeTheEndIsAnError) {
  // It accepts the stream and sends its summary at once, before any slice: no empty mesh
  // passes for the result.
  FakeServer server([](int client) {
    proto::ServerMessage accepted, summary;
    accepted.mutable_accepted()->mutable_limits()->set_max_frame_bytes(proto::kDefaultMaxFrameBytes);
    summary.mutable_summary();
    const std::string frames = proto::encode_frame(accepted, false, proto::kDefaultMaxFrameBytes) +
                               proto::encode_frame(summary, false, proto::kDefaultMaxFrameBytes);
    if (::write(client, frames.data(), frames.size()) != static_cast<ssize_t>(frames.size())) return;
  });
  expect_replay_fails(server, {"--slice-points", "200"}, "summary before the stream's end");
}

TEST_F(Convectd, ASlowReplayIsNoTimeout) {
  // At a scanner's slow pace (--rate) the client pauses longer than --timeout between slices;
  // the server owes nothing then, and the replay completes as a local stream does.
  const std::string input = write_xyz(dir_, "torus.xyz", random_on_torus(1200, 1, 1.0, 0.35, 0.002));
  const std::string out = dir_.file("slow.ply");
  const std::vector<std::string> flags = {"--slice-points", "300", "--axis", "x"};
  const RunResult r = replay(input, out, concat(flags, {"--rate", "400", "--timeout", "0.3", "--quiet"}));
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_TRUE(same_triangles(triangles_of_mesh(out), local_stream(dir_, input, local_flags(flags))));
}

TEST_F(Convectd, ReplayOfAnUnreachableServerFailsAndWritesNothing) {
  // A port nobody listens on: bound, then released.
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = 0;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  socklen_t len = sizeof a;
  ASSERT_EQ(::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len), 0);
  const std::string dead = "127.0.0.1:" + std::to_string(ntohs(a.sin_port));
  ::close(fd);
  const std::string input = dataset_path("blobby.xyz"), output = dir_.file("never.ply");
  const RunResult r = run_tool(dir_, "convect-replay", {"--connect", dead, input, output});
  EXPECT_EQ(r.exit_code, 1) << describe(r);
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << describe(r);
  EXPECT_FALSE(std::filesystem::exists(output));
  const RunResult s = run_tool(dir_, "convect-replay", {"--status", dead});
  EXPECT_EQ(s.exit_code, 1) << describe(s);
  EXPECT_EQ(s.err.rfind("error: ", 0), 0u) << describe(s);
}

TEST_F(Convectd, ReplayUsageErrorsExitWithTwo) {
  const std::string start = "--connect " + address() + " " + dataset_path("blobby.xyz");
  const std::string out = " " + dir_.file("o.ply");
  for (const std::string& args : std::vector<std::string>{"", "--connect " + address(), start, start + out + " --bogus",
                                                          start + out + " --axis w", start + out + " --slice-points 0",
                                                          start + out + " --rate x", start + out + " --nested --raw",
                                                          start + out + " --open --raw", "--status",
                                                          "--connect localhost " + dataset_path("blobby.xyz") + out}) {
    const RunResult r = run_tool(dir_, "convect-replay", split_words(args));
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << describe(r);
  }
  EXPECT_FALSE(std::filesystem::exists(dir_.file("o.ply")));
  // Nothing written over the input (a copy here), by the mesh or by the statistics.
  const std::string copy = dir_.file("copy.xyz");
  std::filesystem::copy_file(dataset_path("blobby.xyz"), copy);
  const auto size = std::filesystem::file_size(copy);
  for (const std::string& args : {"--connect " + address() + " " + copy + " " + copy,
                                  "--connect " + address() + " " + copy + out + " --stats " + copy}) {
    const RunResult r = run_tool(dir_, "convect-replay", split_words(args));
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    EXPECT_NE(r.err.find("is the input file"), std::string::npos) << describe(r);
  }
  EXPECT_EQ(std::filesystem::file_size(copy), size);
  EXPECT_FALSE(std::filesystem::exists(dir_.file("o.ply")));
  // An output folder that does not exist is named before the replay starts (exit 1, as convect).
  const RunResult missing = run_tool(dir_, "convect-replay", split_words(start + " " + dir_.file("no/o.ply")));
  EXPECT_EQ(missing.exit_code, 1) << describe(missing);
  EXPECT_NE(missing.err.find("the output folder " + dir_.file("no") + " does not exist"), std::string::npos)
      << describe(missing);
  EXPECT_TRUE(serves(address()));
}

// ---------------------------------------------------------------------------------------------
// Status.

TEST_F(Convectd, StatusReportsMetrics) {
  const SmallStream& s = small_stream();
  ASSERT_TRUE(run_session(address(), open_message(s.input.box), s.slices).complete());
  const RunResult r = run_tool(dir_, "convect-replay", {"--status", address()});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_NE(r.out.find("convectd_"), std::string::npos) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex("(^|\n)convectd_[a-z_]*session[a-z_]* [0-9]")))
      << "no sessions metric in:\n" << r.out;
  // Prometheus text: every sample line is NAME[{LABELS}] VALUE; comments start with #.
  std::istringstream lines(r.out);
  std::string line;
  const std::regex sample(R"(^[a-zA-Z_:][a-zA-Z0-9_:]*(\{[^}]*\})? [-+0-9.eEinfaINFA]+( [0-9]+)?$)");
  while (std::getline(lines, line))
    if (!line.empty() && line[0] != '#') {
      EXPECT_TRUE(std::regex_match(line, sample)) << "'" << line << "'";
    }
  // The same text through a raw StatusRequest, and the server closes.
  std::string problem;
  const auto status = query_status(address(), &problem);
  ASSERT_TRUE(status.has_value()) << problem;
  EXPECT_NE(status->prometheus_text().find("convectd_"), std::string::npos);
  // No stream is open: Status.sessions (and the sessions_active gauge) count stream sessions.
  EXPECT_EQ(wait_for_sessions_at_most(address(), 0, milliseconds(3000)), 0u)
      << "a status connection on an idle server; its text:\n" << status->prometheus_text();
  EXPECT_EQ(metric_value(status->prometheus_text(), "convectd_sessions_total"), 1.0) << status->prometheus_text();
  EXPECT_EQ(metric_value(status->prometheus_text(), "convectd_sessions_finished_total"), 1.0)
      << status->prometheus_text();
}

// ---------------------------------------------------------------------------------------------
// Stopping.

TEST_F(Convectd, SigtermDuringASessionTellsTheClient) {
  const SortedInput in = sorted_input(dir_, "open.xyz", random_on_torus(3000, 51));
  const auto slices = slices_of(in, 100);
  auto c = open_session(address(), open_message(in.box));
  for (std::size_t i = 0; i < 5; ++i) ASSERT_TRUE(c->send(slices[i]));
  std::string how;
  server_->process().signal(SIGTERM);
  const Ending e = receive_until_end(*c);
  if (e.error) {
    EXPECT_TRUE(ended_with_error(e, proto::SHUTTING_DOWN));
  } else {
    EXPECT_EQ(e.end, Received::closed) << e.describe();
  }
  for (const auto& m : e.messages) EXPECT_FALSE(m.has_summary()) << e.describe();
  const int code = server_->stop(SIGTERM, &how);
  EXPECT_EQ(code, 0) << how << "\n" << server_->log();
  server_.reset();  // stopped here, not in TearDown
}

TEST_F(Convectd, SigtermDuringAReplayFailsTheReplayAndWritesNothing) {
  const std::string input = write_xyz(dir_, "slow.xyz", random_on_torus(6000, 52));
  const std::string output = dir_.file("interrupted.ply");
  const double accepted_before = sessions_total(address());
  auto p = start_tool(dir_, "convect-replay",
                      {"--connect", address(), input, output, "--slice-points", "100", "--rate", "2000", "--quiet"});
  ASSERT_TRUE(wait_for_accepted_sessions(address(), accepted_before, *p))
      << "the replay's stream was never accepted; replay " << p->describe() << ": " << p->err();
  std::this_thread::sleep_for(milliseconds(200));  // some slices on the way
  std::string how;
  EXPECT_EQ(server_->stop(SIGTERM, &how), 0) << how << "\n" << server_->log();
  server_.reset();
  ASSERT_TRUE(p->wait_for(kWait)) << "the replay did not end after the server stopped";
  EXPECT_EQ(p->exit_code(), 1) << p->describe() << ": " << p->err();
  EXPECT_EQ(p->err().rfind("error: ", 0), 0u) << p->err();
  EXPECT_NE(p->err().find("SHUTTING_DOWN"), std::string::npos) << p->err();
  EXPECT_FALSE(std::filesystem::exists(output));
}

TEST(ConvectdStop, SigintStopsCleanly) {
  TempDir dir;
  Server server(dir);
  EXPECT_TRUE(serves(server.address()));
  std::string how;
  EXPECT_EQ(server.stop(SIGINT, &how), 0) << how << "\n" << server.log();
}

TEST(ConvectdStop, SigtermRightAfterAClientConnects) {
  // A connection the server is accepting while the signal arrives must be told (or closed) too:
  // the server may not wait for its idle timeout (60 s by default) to stop. Several rounds, as
  // the signal and the accept race.
  TempDir dir;
  for (int round = 0; round < 10; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    Server server(dir);
    FrameClient idle(server.address());  // connected, never sends a byte
    std::string how;
    // The server closes sessions it cannot tell within 2 s; 10 s is ample.
    ASSERT_EQ(server.stop(SIGTERM, &how, milliseconds(10000)), 0) << how << "\n" << server.log();
    const Ending e = receive_until_end(idle);
    EXPECT_TRUE(e.end == Received::closed || e.end == Received::reset) << e.describe();
    if (e.error) {
      EXPECT_TRUE(ended_with_error(e, proto::SHUTTING_DOWN));
    }
  }
}

TEST(ConvectdCli, BadFlagsExitWithTwoAndATakenPortWithOne) {
  TempDir dir;
  for (const std::string& args : {std::string("--bogus"), std::string("--threads 0"), std::string("--listen"),
                                  std::string("--max-sessions x"), std::string("--idle-timeout -1")}) {
    const RunResult r = run_tool(dir, "convectd", split_words(args));
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << describe(r);
  }
  Server server(dir);
  const RunResult taken = run_tool(dir, "convectd", {"--listen", server.address()});
  EXPECT_EQ(taken.exit_code, 1) << describe(taken);
  EXPECT_EQ(taken.err.rfind("error: ", 0), 0u) << describe(taken);
  EXPECT_EQ(taken.out.find("listening"), std::string::npos) << describe(taken);
  EXPECT_TRUE(serves(server.address()));
  std::string how;
  EXPECT_EQ(server.stop(SIGTERM, &how), 0) << how << "\n" << server.log();
}

// ---------------------------------------------------------------------------------------------
// Limits.

/// Stops a limits test's server, which must exit 0.
void stop_ok(Server& server) {
  std::string how;
  EXPECT_EQ(server.stop(SIGTERM, &how), 0) << how << "\n" << server.log();
}

TEST(ConvectdLimits, LimitsAreAnnouncedInAccepted) {
  TempDir dir;
  Server server(dir, {"--max-points", "1000", "--idle-timeout", "7", "--max-frame-bytes", "65536",
                      "--max-session-memory", "64"});
  proto::Accepted accepted;
  auto c = open_session(server.address(), open_message(kBox), &accepted);
  EXPECT_EQ(accepted.limits().max_points(), 1000u);
  EXPECT_EQ(accepted.limits().idle_timeout_ms(), 7000u);
  EXPECT_EQ(accepted.limits().max_frame_bytes(), 65536u);
  EXPECT_EQ(accepted.limits().max_memory_bytes(), 64ull << 20);
  c.reset();
  stop_ok(server);
}

TEST(ConvectdLimits, PointLimit) {
  TempDir dir;
  Server server(dir, {"--max-points", "1000"});
  const SortedInput in = sorted_input(dir, "many.xyz", random_on_torus(1500, 61));
  const auto slices = slices_of(in, 100);
  {  // 1100 points in 11 slices: the last one crosses the limit.
    auto c = open_session(server.address(), open_message(in.box));
    for (std::size_t i = 0; i < 11; ++i) ASSERT_TRUE(c->send(slices[i]));
    const Ending e = receive_until_end(*c);
    EXPECT_TRUE(ended_with_error(e, proto::POINT_LIMIT));
    if (e.error && e.error->has_sequence()) {
      EXPECT_LE(e.error->sequence(), 10u) << e.describe();
    }
  }
  {  // The limit is per session: 900 points pass.
    const SortedInput small = sorted_input(dir, "fewer.xyz", random_on_torus(900, 62));
    const SessionResult r = run_session(server.address(), open_message(small.box), slices_of(small, 100));
    EXPECT_TRUE(r.complete());
    EXPECT_TRUE(same_triangles(r.triangles, local_stream(dir, small.path, {"--slice-points", "100"})));
  }
  {  // convect-replay is told, fails with exit code 1 and writes nothing.
    const std::string output = dir.file("limited.ply");
    const RunResult r = run_tool(dir, "convect-replay",
                                 {"--connect", server.address(), in.path, output, "--slice-points", "100", "--quiet"});
    EXPECT_EQ(r.exit_code, 1) << describe(r);
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << describe(r);
    EXPECT_NE(r.err.find("POINT_LIMIT"), std::string::npos) << describe(r);
    EXPECT_FALSE(std::filesystem::exists(output));
  }
  stop_ok(server);
}

TEST(ConvectdLimits, MemoryLimit) {
  TempDir dir;
  Server server(dir, {"--max-session-memory", "4"});
  const SortedInput in = sorted_input(dir, "heavy.xyz", random_on_sphere(30000, 63));
  auto c = open_session(server.address(), open_message(in.box));
  // One slice with every point: the engine holds them all at once, well above 4 MB.
  ASSERT_TRUE(c->send(slices_of(in, in.points.size())[0]));
  const Ending e = receive_until_end(*c);
  EXPECT_TRUE(ended_with_error(e, proto::MEMORY_LIMIT));
  c.reset();
  EXPECT_TRUE(serves(server.address()));  // a small stream fits
  stop_ok(server);
}

TEST(ConvectdLimits, FrameLimitAfterAccepted) {
  TempDir dir;
  Server server(dir, {"--max-frame-bytes", "65536"});
  const SortedInput in = sorted_input(dir, "wide.xyz", random_on_torus(4000, 64));
  proto::Accepted accepted;
  auto c = open_session(server.address(), open_message(in.box), &accepted);
  ASSERT_EQ(accepted.limits().max_frame_bytes(), 65536u);
  // 4000 points = 96000 bytes of coordinates in one slice.
  ASSERT_TRUE(c->send_bytes(plain_frame(slices_of(in, in.points.size())[0])));
  EXPECT_TRUE(ended_with_error(receive_until_end(*c), proto::FRAME_TOO_LARGE));
  c.reset();
  // Slices within the limit pass, also through convect-replay.
  const SessionResult r = run_session(server.address(), open_message(in.box), slices_of(in, 500));
  EXPECT_TRUE(r.complete());
  const std::string output = dir.file("framed.ply");
  const RunResult replay = run_tool(
      dir, "convect-replay", {"--connect", server.address(), in.path, output, "--slice-points", "500", "--quiet"});
  EXPECT_EQ(replay.exit_code, 0) << describe(replay);
  EXPECT_TRUE(same_triangles(triangles_of_mesh(output), local_stream(dir, in.path, {"--slice-points", "500"})));
  // The shark's sheet, written in parts and turned once complete (Patch.turned_sheets): the
  // patches cut to fit the frames keep each triangle's sheet mark and the turn after them.
  const std::string shark = dir.file("shark.ply");
  const std::vector<std::string> shark_flags{"--axis", "x", "--slice-points", "300"};
  const RunResult shark_replay = run_tool(
      dir, "convect-replay",
      concat({"--connect", server.address(), dataset_path("mech-holes-shark.off"), shark, "--quiet"}, shark_flags));
  EXPECT_EQ(shark_replay.exit_code, 0) << describe(shark_replay);
  EXPECT_TRUE(same_triangles(triangles_of_mesh(shark), local_stream(dir, dataset_path("mech-holes-shark.off"), shark_flags)));
  // A replay whose slices cannot fit is refused before anything is written.
  const std::string too_wide = dir.file("too_wide.ply");
  const RunResult refused = run_tool(
      dir, "convect-replay", {"--connect", server.address(), in.path, too_wide, "--slice-points", "4000", "--quiet"});
  EXPECT_EQ(refused.exit_code, 1) << describe(refused);
  EXPECT_EQ(refused.err.rfind("error: ", 0), 0u) << describe(refused);
  EXPECT_FALSE(std::filesystem::exists(too_wide));
  stop_ok(server);
}

TEST(ConvectdLimits, SessionLimit) {
  TempDir dir;
  Server server(dir, {"--max-sessions", "1"});
  const SmallStream& s = small_stream();
  auto first = open_session(server.address(), open_message(s.input.box));
  {  // A second stream while the first is open: SERVER_BUSY (told at once or after OpenStream).
    FrameClient second(server.address());
    if (!second.wait_readable(milliseconds(300))) {
      ASSERT_TRUE(second.send(open_message(s.input.box)));
    }
    EXPECT_TRUE(ended_with_error(receive_until_end(second), proto::SERVER_BUSY));
  }
  {  // Status still answers while the sessions are taken.
    std::string problem;
    const auto status = query_status(server.address(), &problem);
    EXPECT_TRUE(status.has_value()) << problem;
    if (status) {
      EXPECT_EQ(status->sessions(), 1u) << status->prometheus_text();
    }
  }
  // The first session goes on and completes.
  for (const auto& slice : s.slices) ASSERT_TRUE(first->send(slice));
  ASSERT_TRUE(first->send(finish_message()));
  const Ending done = receive_until_end(*first);
  EXPECT_EQ(done.end, Received::closed) << done.describe();
  ASSERT_FALSE(done.messages.empty());
  EXPECT_TRUE(done.messages.back().has_summary()) << done.describe();
  first.reset();
  // Then the slot is free again (the server may take a moment to count the session out).
  SessionResult r;
  const auto deadline = Clock::now() + kWait;
  do {
    r = run_session(server.address(), open_message(s.input.box), s.slices);
    if (r.accepted || r.open_failure.find("SERVER_BUSY") == std::string::npos) break;
    std::this_thread::sleep_for(milliseconds(20));
  } while (Clock::now() < deadline);
  EXPECT_TRUE(r.complete());
  EXPECT_TRUE(same_triangles(r.triangles, s.expected));
  stop_ok(server);
}

TEST(ConvectdLimits, IdleTimeout) {
  TempDir dir;
  Server server(dir, {"--idle-timeout", "1"});
  {  // Opens, then says nothing.
    proto::Accepted accepted;
    auto c = open_session(server.address(), open_message(kBox), &accepted);
    EXPECT_EQ(accepted.limits().idle_timeout_ms(), 1000u);
    EXPECT_TRUE(ended_with_error(receive_until_end(*c), proto::IDLE_TIMEOUT));
  }
  {  // Sends a slice, then says nothing.
    auto c = open_session(server.address(), open_message(kBox));
    ASSERT_TRUE(c->send(slice_message(0, kSlice0, kBound0)));
    const Ending e = receive_until_end(*c);
    EXPECT_TRUE(ended_with_error(e, proto::IDLE_TIMEOUT));
  }
  {  // Connects and never sends a byte: the server does not keep it forever.
    FrameClient c(server.address());
    const Ending e = receive_until_end(c);
    EXPECT_TRUE(e.end == Received::closed || e.end == Received::reset) << e.describe();
    if (e.error) {
      EXPECT_TRUE(ended_with_error(e, proto::IDLE_TIMEOUT));
    }
  }
  {  // A client that keeps sending, slower than it computes but faster than the timeout, is served.
    const SmallStream& s = small_stream();
    auto c = open_session(server.address(), open_message(s.input.box));
    for (std::size_t i = 0; i < s.slices.size(); ++i) {
      ASSERT_TRUE(c->send(s.slices[i]));
      std::this_thread::sleep_for(milliseconds(200));
    }
    ASSERT_TRUE(c->send(finish_message()));
    const Ending e = receive_until_end(*c);
    EXPECT_FALSE(e.error.has_value()) << e.describe();
    ASSERT_FALSE(e.messages.empty());
    EXPECT_TRUE(e.messages.back().has_summary()) << e.describe();
  }
  EXPECT_TRUE(serves(server.address()));
  stop_ok(server);
}

}  // namespace
}  // namespace convect::server_test
