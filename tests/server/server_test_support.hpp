#pragma once
// Helpers of the end-to-end tests of convectd and convect-replay: child processes (the server,
// the clients, `convect --stream` as the reference), a frame client on a plain POSIX socket with
// receive deadlines (so that a misbehaving server fails a test instead of hanging it), raw
// protocol sessions checked for consistency, and triangle sets compared by coordinates.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "convect.pb.h"
#include "convect/core/geometry_types.hpp"
#include "convect/core/mesh_io.hpp"
#include "convect/proto/frame.hpp"
#include "core/io/io_test_support.hpp"
#include "server_test_config.hpp"

namespace convect::server_test {

using core::Vec3;
using core::test::TempDir;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

/// How long a test waits for something the server must do (generous: a safety net against a hang,
/// never a measurement).
constexpr milliseconds kWait{20000};

inline std::string bin(const std::string& name) { return std::string(CONVECT_SERVER_TEST_BIN_DIR) + "/" + name; }

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

inline std::vector<std::string> split_words(const std::string& text) {
  std::istringstream in(text);
  return {std::istream_iterator<std::string>(in), std::istream_iterator<std::string>()};
}

inline int unique_number() {
  static std::atomic<int> counter{0};
  return counter++;
}

// ---------------------------------------------------------------------------------------------
// Child processes.

/// A child process with stdout and stderr in files; killed (SIGKILL) and reaped on destruction
/// when still running.
class Process {
 public:
  Process(const std::vector<std::string>& argv, const std::string& out_path, const std::string& err_path)
      : argv_(argv), out_path_(out_path), err_path_(err_path) {
    std::vector<char*> args;
    for (const std::string& a : argv_) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid_ == 0) {
      // Only async-signal-safe calls from here on.
      const int in = ::open("/dev/null", O_RDONLY);
      const int out = ::open(out_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err = ::open(err_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (in < 0 || out < 0 || err < 0) ::_exit(126);
      ::dup2(in, 0);
      ::dup2(out, 1);
      ::dup2(err, 2);
      // No socket or file of the test process may leak into the child (a test that closes a
      // connection must really close it).
      for (int fd = 3; fd < 4096; ++fd) ::close(fd);
      ::signal(SIGPIPE, SIG_DFL);
      ::signal(SIGTERM, SIG_DFL);
      ::signal(SIGINT, SIG_DFL);
      sigset_t none;
      sigemptyset(&none);
      ::sigprocmask(SIG_SETMASK, &none, nullptr);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
  }
  ~Process() {
    if (!reaped_) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  pid_t pid() const { return pid_; }
  void signal(int sig) {
    if (!reaped_) ::kill(pid_, sig);
  }
  /// Reaps the child if it has ended; true when it has.
  bool poll() {
    if (reaped_) return true;
    const pid_t r = ::waitpid(pid_, &status_, WNOHANG);
    if (r == pid_) reaped_ = true;
    return reaped_;
  }
  /// Waits up to `timeout` for the child to end; true when it has.
  bool wait_for(milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (!poll()) {
      if (Clock::now() >= deadline) return false;
      std::this_thread::sleep_for(milliseconds(5));
    }
    return true;
  }
  bool running() { return !poll(); }
  /// The exit code, or -1 when the child did not exit normally (or still runs).
  int exit_code() const { return reaped_ && WIFEXITED(status_) ? WEXITSTATUS(status_) : -1; }
  /// The signal that killed the child, or 0.
  int term_signal() const { return reaped_ && WIFSIGNALED(status_) ? WTERMSIG(status_) : 0; }
  std::string describe() const {
    if (!reaped_) return "still running";
    if (WIFEXITED(status_)) return "exit code " + std::to_string(WEXITSTATUS(status_));
    if (WIFSIGNALED(status_)) return "killed by signal " + std::to_string(WTERMSIG(status_));
    return "status " + std::to_string(status_);
  }
  std::string out() const { return slurp(out_path_); }
  std::string err() const { return slurp(err_path_); }
  std::string command() const {
    std::string s;
    for (const std::string& a : argv_) s += (s.empty() ? "" : " ") + a;
    return s;
  }

 private:
  std::vector<std::string> argv_;
  std::string out_path_, err_path_;
  pid_t pid_ = -1;
  int status_ = 0;
  bool reaped_ = false;
};

struct RunResult {
  int exit_code = -1;
  std::string out, err, command, how;  // how: "exit code N" or "killed by signal S"
};

inline std::unique_ptr<Process> start_tool(const TempDir& dir, const std::string& tool,
                                           const std::vector<std::string>& args) {
  std::vector<std::string> argv{bin(tool)};
  argv.insert(argv.end(), args.begin(), args.end());
  const std::string tag = tool + "_" + std::to_string(unique_number());
  return std::make_unique<Process>(argv, dir.file(tag + ".out"), dir.file(tag + ".err"));
}

/// Runs `tool ARGS` to its end (killed after a generous safety timeout).
inline RunResult run_tool(const TempDir& dir, const std::string& tool, const std::vector<std::string>& args,
                          milliseconds timeout = milliseconds(120000)) {
  auto p = start_tool(dir, tool, args);
  if (!p->wait_for(timeout)) {
    p->signal(SIGKILL);
    p->wait_for(kWait);
  }
  return {p->exit_code(), p->out(), p->err(), p->command(), p->describe()};
}

inline std::string describe(const RunResult& r) {
  return "`" + r.command + "`: " + r.how + "\nstdout: " + r.out + "\nstderr: " + r.err;
}

/// A running convectd on 127.0.0.1 and a port the OS chose.
class Server {
 public:
  Server(const TempDir& dir, const std::vector<std::string>& flags = {}) {
    std::vector<std::string> args{"--listen", "127.0.0.1:0", "--threads", "2"};
    args.insert(args.end(), flags.begin(), flags.end());
    process_ = start_tool(dir, "convectd", args);
    const auto deadline = Clock::now() + kWait;
    const std::string prefix = "convectd listening on ";
    for (;;) {
      const std::string out = process_->out();
      const auto eol = out.find('\n');
      if (eol != std::string::npos) {
        const std::string line = out.substr(0, eol);
        if (line.rfind(prefix, 0) != 0)
          throw std::runtime_error("convectd's first line is not '" + prefix + "HOST:PORT': '" + line + "'");
        address_ = line.substr(prefix.size());
        if (address_.rfind("127.0.0.1:", 0) != 0 || address_.size() <= 10)
          throw std::runtime_error("convectd listens on an unexpected address: '" + line + "'");
        break;
      }
      if (!process_->running())
        throw std::runtime_error("convectd ended before listening (" + process_->describe() + "): " +
                                 process_->command() + "\nstderr: " + process_->err());
      if (Clock::now() > deadline) throw std::runtime_error("convectd printed no listening line: " + process_->err());
      std::this_thread::sleep_for(milliseconds(5));
    }
  }

  const std::string& address() const { return address_; }
  Process& process() { return *process_; }
  std::string log() const { return process_->err(); }

  /// Sends `sig` and waits for the server to end; its exit code (-1 when it did not exit normally;
  /// it is then killed). `how` tells what happened.
  int stop(int sig = SIGTERM, std::string* how = nullptr, milliseconds timeout = kWait) {
    process_->signal(sig);
    if (!process_->wait_for(timeout)) {
      if (how) *how = "did not stop within " + std::to_string(timeout.count()) + " ms; killed";
      process_->signal(SIGKILL);
      process_->wait_for(kWait);
      return -1;
    }
    if (how) *how = process_->describe();
    return process_->exit_code();
  }

 private:
  std::unique_ptr<Process> process_;
  std::string address_;
};

// ---------------------------------------------------------------------------------------------
// Points and files.

inline double axis_coord(const Vec3& p, proto::Axis axis) {
  return axis == proto::AXIS_X ? p.x : axis == proto::AXIS_Y ? p.y : p.z;
}

inline std::string write_xyz(const TempDir& dir, const std::string& name, const std::vector<Vec3>& points) {
  std::ostringstream text;
  text.precision(17);
  for (const Vec3& p : points) text << p.x << ' ' << p.y << ' ' << p.z << '\n';
  return dir.write(name, text.str());
}

/// Points sorted along an axis (stably), written to a file: what `convect --stream` reads and what
/// a raw session sends.
struct SortedInput {
  std::string path;
  std::vector<Vec3> points;
  proto::Axis axis = proto::AXIS_Z;
  proto::Box box;  // the exact bounding box, as convect's first pass computes it
};

inline SortedInput sorted_input(const TempDir& dir, const std::string& name, std::vector<Vec3> points,
                                proto::Axis axis = proto::AXIS_Z) {
  std::stable_sort(points.begin(), points.end(),
                   [axis](const Vec3& a, const Vec3& b) { return axis_coord(a, axis) < axis_coord(b, axis); });
  SortedInput s;
  s.path = write_xyz(dir, name, points);
  s.points = points;
  s.axis = axis;
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (const Vec3& p : points) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  s.box.mutable_min()->set_x(lo.x);
  s.box.mutable_min()->set_y(lo.y);
  s.box.mutable_min()->set_z(lo.z);
  s.box.mutable_max()->set_x(hi.x);
  s.box.mutable_max()->set_y(hi.y);
  s.box.mutable_max()->set_z(hi.z);
  return s;
}

inline proto::Box make_box(double x0, double y0, double z0, double x1, double y1, double z1) {
  proto::Box b;
  b.mutable_min()->set_x(x0);
  b.mutable_min()->set_y(y0);
  b.mutable_min()->set_z(z0);
  b.mutable_max()->set_x(x1);
  b.mutable_max()->set_y(y1);
  b.mutable_max()->set_z(z1);
  return b;
}

// ---------------------------------------------------------------------------------------------
// Messages.

inline proto::ClientMessage open_message(const proto::Box& box, proto::Axis axis = proto::AXIS_Z, bool raw = false,
                                         double pocket_ratio = 0, bool compress = false,
                                         const std::string& name = "server_tests") {
  proto::ClientMessage m;
  proto::OpenStream& o = *m.mutable_open();
  o.set_protocol_version(proto::PROTOCOL_VERSION_CURRENT);
  *o.mutable_bounds() = box;
  o.set_axis(axis);
  o.mutable_parameters()->set_raw(raw);
  o.mutable_parameters()->set_pocket_ratio(pocket_ratio);
  o.set_client_name(name);
  o.set_compress(compress);
  return m;
}

inline proto::ClientMessage slice_message(std::uint64_t sequence, const std::vector<Vec3>& points,
                                          double next_lower_bound) {
  proto::ClientMessage m;
  proto::Slice& s = *m.mutable_slice();
  s.set_sequence(sequence);
  for (const Vec3& p : points) {
    s.add_coordinates(p.x);
    s.add_coordinates(p.y);
    s.add_coordinates(p.z);
  }
  s.set_next_lower_bound(next_lower_bound);
  return m;
}

inline proto::ClientMessage finish_message() {
  proto::ClientMessage m;
  m.mutable_finish();
  return m;
}

/// The slices `convect --stream --slice-points n` makes of an already sorted file: chunks of n
/// points, each promising its last point's coordinate.
inline std::vector<proto::ClientMessage> slices_of(const SortedInput& in, std::size_t n) {
  std::vector<proto::ClientMessage> out;
  for (std::size_t at = 0; at < in.points.size(); at += n) {
    const std::size_t end = std::min(in.points.size(), at + n);
    const std::vector<Vec3> chunk(in.points.begin() + static_cast<std::ptrdiff_t>(at),
                                  in.points.begin() + static_cast<std::ptrdiff_t>(end));
    out.push_back(slice_message(out.size(), chunk, axis_coord(chunk.back(), in.axis)));
  }
  return out;
}

inline std::string code_name(proto::ErrorCode code) { return proto::ErrorCode_Name(code); }

inline std::string describe(const proto::ServerMessage& m) {
  switch (m.kind_case()) {
    case proto::ServerMessage::kAccepted: return "Accepted";
    case proto::ServerMessage::kPatch: return "Patch(" + std::to_string(m.patch().triangles_size() / 3) + " triangles)";
    case proto::ServerMessage::kProgress: return "Progress";
    case proto::ServerMessage::kError:
      return "Error(" + code_name(m.error().code()) + ", '" + m.error().message() + "'" +
             (m.error().has_sequence() ? ", sequence " + std::to_string(m.error().sequence()) : std::string()) + ")";
    case proto::ServerMessage::kSummary: return "Summary";
    case proto::ServerMessage::kStatus: return "Status";
    default: return "ServerMessage with no kind";
  }
}

// ---------------------------------------------------------------------------------------------
// A frame client on a POSIX socket, every receive with a deadline.

enum class Received { message, closed, reset, timeout, bad_frame };

inline const char* received_name(Received r) {
  switch (r) {
    case Received::message: return "a message";
    case Received::closed: return "a clean close";
    case Received::reset: return "a connection reset";
    case Received::timeout: return "nothing (timeout)";
    case Received::bad_frame: return "a bad frame";
  }
  return "?";
}

class FrameClient {
 public:
  /// Connects to "127.0.0.1:PORT". `receive_buffer` > 0 shrinks the socket's receive buffer (a
  /// slow reader with a small window). Throws std::runtime_error when the connection fails.
  explicit FrameClient(const std::string& address, int receive_buffer = 0) {
    const auto colon = address.rfind(':');
    if (colon == std::string::npos) throw std::runtime_error("bad address " + address);
    const std::string host = address.substr(0, colon);
    const int port = std::stoi(address.substr(colon + 1));
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
    if (receive_buffer > 0) ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof receive_buffer);
    const int one = 1;
    ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    if (::inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1) throw std::runtime_error("bad host " + host);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      const std::string why = std::strerror(errno);
      ::close(fd_);
      fd_ = -1;
      throw std::runtime_error("connect to " + address + ": " + why);
    }
  }
  ~FrameClient() { close(); }
  FrameClient(const FrameClient&) = delete;
  FrameClient& operator=(const FrameClient&) = delete;

  /// From Accepted: the limit on frames sent and whether frames may be compressed.
  void set_limits(std::uint32_t max_frame_bytes, bool compress) {
    max_frame_bytes_ = max_frame_bytes;
    compress_ = compress;
  }

  /// Sends bytes as they are; false (and `last_problem`) when the connection is broken.
  bool send_bytes(const std::string& bytes) {
    std::size_t at = 0;
    while (at < bytes.size()) {
      const ssize_t n = ::send(fd_, bytes.data() + at, bytes.size() - at, MSG_NOSIGNAL);
      if (n < 0) {
        if (errno == EINTR) continue;
        send_problem_ = std::strerror(errno);
        return false;
      }
      at += static_cast<std::size_t>(n);
    }
    return true;
  }
  /// Sends one message in a frame (compressed when negotiated).
  bool send(const proto::ClientMessage& m) { return send_bytes(proto::encode_frame(m, compress_, max_frame_bytes_)); }

  /// Receives one message within `timeout`.
  Received receive(proto::ServerMessage& m, milliseconds timeout = kWait) {
    const auto deadline = Clock::now() + timeout;
    std::array<std::uint8_t, proto::kHeaderBytes> header_bytes{};
    Received r = read_exact(reinterpret_cast<char*>(header_bytes.data()), header_bytes.size(), deadline, true);
    if (r != Received::message) return r;
    proto::FrameHeader header;
    try {
      header = proto::parse_header(header_bytes, kReceiveLimit, compress_);
    } catch (const std::exception& e) {
      receive_problem_ = std::string("bad header from the server: ") + e.what();
      return Received::bad_frame;
    }
    std::string payload(header.length, '\0');
    r = read_exact(payload.data(), payload.size(), deadline, false);
    if (r != Received::message) return r;
    try {
      m.Clear();
      proto::decode_payload(header, payload, kReceiveLimit, m);
    } catch (const std::exception& e) {
      receive_problem_ = std::string("bad payload from the server: ") + e.what();
      return Received::bad_frame;
    }
    return Received::message;
  }

  /// Waits up to `timeout` for the socket to become readable (data or end); false on timeout.
  bool wait_readable(milliseconds timeout) {
    pollfd p{fd_, POLLIN, 0};
    return ::poll(&p, 1, static_cast<int>(timeout.count())) > 0;
  }

  void shutdown_send() { ::shutdown(fd_, SHUT_WR); }
  /// Ends both directions (unblocks a send in another thread).
  void shutdown_both() { ::shutdown(fd_, SHUT_RDWR); }
  /// Closes the socket (FIN).
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  /// Closes the socket abortively (RST), as a crashed or vanished client might.
  void abort() {
    if (fd_ < 0) return;
    linger l{1, 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_LINGER, &l, sizeof l);
    close();
  }

  const std::string& send_problem() const { return send_problem_; }
  const std::string& receive_problem() const { return receive_problem_; }

 private:
  static constexpr std::uint32_t kReceiveLimit = 1u << 30;

  Received read_exact(char* data, std::size_t size, Clock::time_point deadline, bool at_frame_start) {
    std::size_t got = 0;
    while (got < size) {
      const auto left = std::chrono::duration_cast<milliseconds>(deadline - Clock::now()).count();
      if (left <= 0) return Received::timeout;
      pollfd p{fd_, POLLIN, 0};
      const int ready = ::poll(&p, 1, static_cast<int>(left));
      if (ready < 0 && errno == EINTR) continue;
      if (ready == 0) return Received::timeout;
      const ssize_t n = ::recv(fd_, data + got, size - got, 0);
      if (n == 0) {
        if (got == 0 && at_frame_start) return Received::closed;
        receive_problem_ = "the server closed the connection inside a frame";
        return Received::bad_frame;
      }
      if (n < 0) {
        if (errno == EINTR || errno == EAGAIN) continue;
        receive_problem_ = std::strerror(errno);
        return Received::reset;
      }
      got += static_cast<std::size_t>(n);
    }
    return Received::message;
  }

  int fd_ = -1;
  std::uint32_t max_frame_bytes_ = proto::kDefaultMaxFrameBytes;
  bool compress_ = false;
  std::string send_problem_, receive_problem_;
};

/// How a connection ended: the Error it carried (if any), the messages before it, and how the
/// connection itself ended after that.
struct Ending {
  std::vector<proto::ServerMessage> messages;  // everything received, the Error included
  std::optional<proto::Error> error;
  Received end = Received::timeout;
  std::string problem;

  std::string describe() const {
    std::string s = "received";
    std::size_t shown = 0;
    for (const auto& m : messages) {
      if (m.has_patch() || m.has_progress()) continue;
      s += " " + server_test::describe(m) + ";";
      ++shown;
    }
    s += " (" + std::to_string(messages.size() - shown) + " patches/progress), then " + received_name(end);
    if (!problem.empty()) s += " (" + problem + ")";
    return s;
  }
};

/// Receives until the connection ends (or nothing comes for `timeout`).
inline Ending receive_until_end(FrameClient& c, milliseconds timeout = kWait) {
  Ending e;
  for (;;) {
    proto::ServerMessage m;
    e.end = c.receive(m, timeout);
    if (e.end != Received::message) {
      e.problem = c.receive_problem();
      return e;
    }
    if (m.has_error() && !e.error) e.error = m.error();
    e.messages.push_back(m);
  }
}

/// The connection carried an Error with `code` as its last message, then ended (a clean close, or
/// a reset: either ends the session).
inline ::testing::AssertionResult ended_with_error(const Ending& e, proto::ErrorCode code) {
  if (!e.error) return ::testing::AssertionFailure() << "expected Error " << code_name(code) << "; " << e.describe();
  if (e.error->code() != code)
    return ::testing::AssertionFailure() << "expected Error " << code_name(code) << "; " << e.describe();
  if (!e.messages.back().has_error())
    return ::testing::AssertionFailure() << "messages followed the Error; " << e.describe();
  if (e.end != Received::closed && e.end != Received::reset)
    return ::testing::AssertionFailure() << "the connection was not closed after the Error; " << e.describe();
  return ::testing::AssertionSuccess();
}

/// Connects, opens a stream and receives Accepted (throws with what came instead).
inline std::unique_ptr<FrameClient> open_session(const std::string& address, const proto::ClientMessage& open,
                                                 proto::Accepted* accepted = nullptr, int receive_buffer = 0) {
  auto c = std::make_unique<FrameClient>(address, receive_buffer);
  if (!c->send(open)) throw std::runtime_error("cannot send OpenStream: " + c->send_problem());
  proto::ServerMessage m;
  const Received r = c->receive(m);
  if (r != Received::message) throw std::runtime_error(std::string("no Accepted: ") + received_name(r));
  if (!m.has_accepted()) throw std::runtime_error("expected Accepted, got " + describe(m));
  c->set_limits(m.accepted().limits().max_frame_bytes() ? m.accepted().limits().max_frame_bytes()
                                                        : proto::kDefaultMaxFrameBytes,
                m.accepted().compress());
  if (accepted) *accepted = m.accepted();
  return c;
}

/// A StatusRequest connection's answer; nullopt (and `problem`) when none came.
inline std::optional<proto::Status> query_status(const std::string& address, std::string* problem = nullptr) {
  FrameClient c(address);
  proto::ClientMessage req;
  req.mutable_status();
  if (!c.send(req)) {
    if (problem) *problem = "cannot send StatusRequest: " + c.send_problem();
    return std::nullopt;
  }
  const Ending e = receive_until_end(c);
  if (e.messages.size() != 1 || !e.messages[0].has_status() || e.end != Received::closed) {
    if (problem) *problem = "expected Status then a clean close; " + e.describe();
    return std::nullopt;
  }
  return e.messages[0].status();
}

// ---------------------------------------------------------------------------------------------
// Triangle sets by coordinates.

using Point3 = std::array<double, 3>;
using Tri = std::array<Point3, 3>;
using TriangleSet = std::multiset<Tri>;

/// A triangle rotated to start at its smallest vertex (orientation kept).
inline Tri canonical(Point3 a, Point3 b, Point3 c) {
  Tri t{a, b, c};
  std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  return t;
}

inline TriangleSet triangles_of_mesh(const std::string& path) {
  const core::Mesh m = core::read_mesh(path);
  TriangleSet out;
  auto p = [&](std::uint32_t i) { return Point3{m.vertices[i].x, m.vertices[i].y, m.vertices[i].z}; };
  for (const auto& t : m.triangles) out.insert(canonical(p(t[0]), p(t[1]), p(t[2])));
  return out;
}

inline std::string str(const Tri& t) {
  std::ostringstream s;
  s.precision(17);
  for (const Point3& p : t) s << "(" << p[0] << " " << p[1] << " " << p[2] << ")";
  return s.str();
}

inline ::testing::AssertionResult same_triangles(const TriangleSet& actual, const TriangleSet& expected) {
  if (actual == expected) return ::testing::AssertionSuccess();
  std::vector<Tri> missing, extra;
  std::set_difference(expected.begin(), expected.end(), actual.begin(), actual.end(), std::back_inserter(missing));
  std::set_difference(actual.begin(), actual.end(), expected.begin(), expected.end(), std::back_inserter(extra));
  auto r = ::testing::AssertionFailure();
  r << actual.size() << " triangles, expected " << expected.size() << ": " << missing.size() << " missing, "
    << extra.size() << " extra";
  for (std::size_t i = 0; i < std::min<std::size_t>(3, missing.size()); ++i) r << "\n  missing " << str(missing[i]);
  for (std::size_t i = 0; i < std::min<std::size_t>(3, extra.size()); ++i) r << "\n  extra " << str(extra[i]);
  return r;
}

/// The triangles of `convect INPUT OUT --stream --quiet FLAGS` (throws when it fails).
inline TriangleSet local_stream(const TempDir& dir, const std::string& input, const std::vector<std::string>& flags) {
  const std::string out = dir.file("reference_" + std::to_string(unique_number()) + ".ply");
  std::vector<std::string> args{input, out, "--stream", "--quiet"};
  args.insert(args.end(), flags.begin(), flags.end());
  const RunResult r = run_tool(dir, "convect", args);
  if (r.exit_code != 0) throw std::runtime_error("the reference run failed: " + describe(r));
  TriangleSet t = triangles_of_mesh(out);
  if (t.empty()) throw std::runtime_error("the reference run made no triangle: " + describe(r));
  return t;
}

// ---------------------------------------------------------------------------------------------
// Raw protocol sessions.

struct SessionOptions {
  milliseconds delay_before_reading{0};  // a late reader
  milliseconds delay_per_message{0};     // a slow reader ...
  std::size_t slow_messages = 0;         // ... for this many messages
  int receive_buffer = 0;                // SO_RCVBUF of the client socket (0: the default)
  bool compress = false;
  bool half_close_after_finish = false;  // shutdown(SHUT_WR) after Finish
};

/// Everything a session received, the union of its patches, and any inconsistency seen.
struct SessionResult {
  std::optional<proto::Accepted> accepted;
  std::size_t patches = 0, progress = 0, triangles_received = 0;
  std::optional<proto::Summary> summary;
  std::optional<proto::Error> error;
  Received end = Received::timeout;
  TriangleSet triangles;
  std::vector<std::string> problems;
  std::string open_failure;

  std::string describe() const {
    std::ostringstream s;
    s << (accepted ? "accepted" : "not accepted (" + open_failure + ")") << ", " << patches << " patches, "
      << progress << " progress, " << triangles_received << " triangles, "
      << (summary ? "a Summary" : "no Summary");
    if (error) s << ", Error " << code_name(error->code()) << " '" << error->message() << "'";
    s << ", then " << received_name(end);
    for (const std::string& p : problems) s << "\n  problem: " << p;
    return s.str();
  }
  /// A complete session: Accepted, patches, Summary, a clean close, nothing inconsistent.
  ::testing::AssertionResult complete() const {
    if (accepted && summary && !error && end == Received::closed && problems.empty())
      return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "incomplete session: " << describe();
  }
};

/// Collects patches, checking them against the protocol: no vertex announced twice, triangles
/// only on announced and unretired vertices, retirement only of announced vertices,
/// completed_sequence non-decreasing and within the slices sent.
class PatchAssembler {
 public:
  explicit PatchAssembler(std::uint64_t slices) : slices_(slices) {}

  void add(const proto::Patch& p, SessionResult& r) {
    auto problem = [&](const std::string& what) {
      if (r.problems.size() < 10) r.problems.push_back("patch " + std::to_string(r.patches) + ": " + what);
    };
    ++r.patches;
    if (any_ && p.completed_sequence() < last_completed_)
      problem("completed_sequence went back from " + std::to_string(last_completed_) + " to " +
              std::to_string(p.completed_sequence()));
    if (p.completed_sequence() > slices_)
      problem("completed_sequence " + std::to_string(p.completed_sequence()) + " beyond the " +
              std::to_string(slices_) + " slices sent");
    any_ = true;
    last_completed_ = p.completed_sequence();
    if (p.vertex_coordinates_size() != 3 * p.vertex_ids_size())
      problem(std::to_string(p.vertex_ids_size()) + " vertex ids but " + std::to_string(p.vertex_coordinates_size()) +
              " coordinates");
    for (int i = 0; i < p.vertex_ids_size() && 3 * i + 2 < p.vertex_coordinates_size(); ++i) {
      const std::uint64_t id = p.vertex_ids(i);
      const Point3 c{p.vertex_coordinates(3 * i), p.vertex_coordinates(3 * i + 1), p.vertex_coordinates(3 * i + 2)};
      if (!vertices_.emplace(id, c).second) problem("vertex " + std::to_string(id) + " announced twice");
    }
    if (p.triangles_size() % 3 != 0) problem(std::to_string(p.triangles_size()) + " triangle ids, not a multiple of 3");
    for (int t = 0; t + 2 < p.triangles_size(); t += 3) {
      std::array<Point3, 3> c;
      bool ok = true;
      for (int k = 0; k < 3; ++k) {
        const std::uint64_t id = p.triangles(t + k);
        const auto it = vertices_.find(id);
        if (it == vertices_.end()) {
          problem("a triangle uses vertex " + std::to_string(id) + ", never announced");
          ok = false;
        } else {
          if (retired_.count(id)) problem("a triangle uses vertex " + std::to_string(id) + " after its retirement");
          c[static_cast<std::size_t>(k)] = it->second;
        }
      }
      ++r.triangles_received;
      if (ok) r.triangles.insert(canonical(c[0], c[1], c[2]));
    }
    for (const std::uint64_t id : p.retired()) {
      if (!vertices_.count(id)) problem("retires vertex " + std::to_string(id) + ", never announced");
      if (!retired_.insert(id).second) problem("retires vertex " + std::to_string(id) + " twice");
    }
  }
  std::uint64_t last_completed() const { return last_completed_; }

 private:
  std::uint64_t slices_;
  std::unordered_map<std::uint64_t, Point3> vertices_;
  std::unordered_set<std::uint64_t> retired_;
  std::uint64_t last_completed_ = 0;
  bool any_ = false;
};

/// Runs a whole session: OpenStream, Accepted, then the slices and Finish from a sender thread
/// while this thread receives (late or slowly when asked), until the server closes.
inline SessionResult run_session(const std::string& address, proto::ClientMessage open,
                                 const std::vector<proto::ClientMessage>& slices, const SessionOptions& o = {}) {
  SessionResult r;
  open.mutable_open()->set_compress(o.compress);
  std::unique_ptr<FrameClient> c;
  proto::Accepted accepted;
  try {
    c = open_session(address, open, &accepted, o.receive_buffer);
  } catch (const std::exception& e) {
    r.open_failure = e.what();
    return r;
  }
  r.accepted = accepted;
  if (o.compress && !accepted.compress()) r.problems.push_back("compression asked for but not granted");
  std::atomic<bool> send_failed{false};
  std::string send_problem;
  std::thread sender([&] {
    for (const auto& s : slices)
      if (!c->send(s)) {
        send_failed = true;
        send_problem = c->send_problem();
        return;
      }
    if (!c->send(finish_message())) {
      send_failed = true;
      send_problem = c->send_problem();
      return;
    }
    if (o.half_close_after_finish) c->shutdown_send();
  });
  if (o.delay_before_reading.count() > 0) std::this_thread::sleep_for(o.delay_before_reading);
  PatchAssembler assembler(slices.size());
  std::uint64_t points_sent = 0;
  for (const auto& s : slices) points_sent += static_cast<std::uint64_t>(s.slice().coordinates_size() / 3);
  for (std::size_t n = 0;; ++n) {
    if (n < o.slow_messages && o.delay_per_message.count() > 0) std::this_thread::sleep_for(o.delay_per_message);
    proto::ServerMessage m;
    r.end = c->receive(m);
    if (r.end != Received::message) {
      if (!c->receive_problem().empty() && r.end != Received::closed) r.problems.push_back(c->receive_problem());
      break;
    }
    if (r.summary || r.error) r.problems.push_back("a message after the Summary or Error: " + describe(m));
    switch (m.kind_case()) {
      case proto::ServerMessage::kPatch: assembler.add(m.patch(), r); break;
      case proto::ServerMessage::kProgress: ++r.progress; break;
      case proto::ServerMessage::kSummary: r.summary = m.summary(); break;
      case proto::ServerMessage::kError: r.error = m.error(); break;
      default: r.problems.push_back("unexpected " + describe(m)); break;
    }
  }
  c->shutdown_both();  // a sender still blocked (the server stopped reading) gives up
  sender.join();
  if (send_failed && !r.error) r.problems.push_back("sending failed: " + send_problem);
  if (r.summary) {
    const proto::StreamFigures& f = r.summary->figures();
    if (f.triangles() != r.triangles_received)
      r.problems.push_back("Summary says " + std::to_string(f.triangles()) + " triangles, the patches held " +
                           std::to_string(r.triangles_received));
    if (r.summary->patches() != r.patches)
      r.problems.push_back("Summary says " + std::to_string(r.summary->patches()) + " patches, " +
                           std::to_string(r.patches) + " arrived");
    if (f.points() != points_sent)
      r.problems.push_back("Summary says " + std::to_string(f.points()) + " points, " + std::to_string(points_sent) +
                           " were sent");
    if (r.patches > 0 && assembler.last_completed() != slices.size())
      r.problems.push_back("the last patch has completed_sequence " + std::to_string(assembler.last_completed()) +
                           ", expected " + std::to_string(slices.size()) + " (the last slice's + 1)");
  }
  return r;
}

}  // namespace convect::server_test
