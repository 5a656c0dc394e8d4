#include "convect/server/server.hpp"

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <mutex>
#include <thread>
#include <vector>

#include "convect/proto/connection.hpp"
#include "session.hpp"

namespace convect::server {

struct Server::State : std::enable_shared_from_this<Server::State> {
  explicit State(const ServerOptions& o)
      : options(o),
        work(io.get_executor()),
        control(asio::make_strand(io)),
        acceptor(control),
        workers(std::max(1u, o.threads)),
        shutdown_timer(control) {}

  void accept();
  void stop();
  void wait_for_sessions(std::chrono::steady_clock::time_point deadline);
  std::vector<std::shared_ptr<Session>> live_sessions();

  // Declared before the io_context: sessions it still holds when destroyed use them.
  ServerOptions options;
  Metrics metrics;
  std::mutex mutex;  // guards sessions
  std::vector<std::weak_ptr<Session>> sessions;
  std::uint64_t next_id = 1;
  bool stopping = false;  // on `control` only
  asio::io_context io;
  // Keeps run() going while a session only waits for its engine job; released by stop().
  asio::executor_work_guard<asio::io_context::executor_type> work;
  // Accepting and stopping run on one strand: a connection accepted as the server stops is
  // either refused or registered before the sessions are told.
  asio::strand<asio::io_context::executor_type> control;
  tcp::acceptor acceptor;
  asio::thread_pool workers;
  asio::steady_timer shutdown_timer;
};

std::vector<std::shared_ptr<Session>> Server::State::live_sessions() {
  std::lock_guard<std::mutex> lock(mutex);
  std::vector<std::shared_ptr<Session>> live;
  std::vector<std::weak_ptr<Session>> kept;
  for (auto& w : sessions)
    if (auto s = w.lock()) {
      live.push_back(s);
      kept.push_back(w);
    }
  sessions.swap(kept);
  return live;
}

void Server::State::accept() {
  acceptor.async_accept(asio::make_strand(io), [self = shared_from_this()](const boost::system::error_code& ec, tcp::socket socket) {
    if (self->stopping) return;
    if (!ec) {
      auto session = std::make_shared<Session>(std::move(socket), self->workers, self->options, self->metrics, self->next_id++);
      {
        std::lock_guard<std::mutex> lock(self->mutex);
        self->sessions.push_back(session);
      }
      session->start();
    } else if (self->options.log) {
      self->options.log("accept failed: " + ec.message());
    }
    self->accept();
  });
}

void Server::State::stop() {
  if (stopping) return;
  stopping = true;
  boost::system::error_code ec;
  acceptor.close(ec);
  for (auto& s : live_sessions()) s->shut_down();
  wait_for_sessions(std::chrono::steady_clock::now() + std::chrono::seconds(2));
}

void Server::State::wait_for_sessions(std::chrono::steady_clock::time_point deadline) {
  // Sessions whose clients do not read their error are closed at the deadline.
  if (live_sessions().empty()) {
    work.reset();
    return;
  }
  if (std::chrono::steady_clock::now() >= deadline) {
    for (auto& s : live_sessions()) s->abort();
    work.reset();
    return;
  }
  shutdown_timer.expires_after(std::chrono::milliseconds(50));
  shutdown_timer.async_wait([self = shared_from_this(), deadline](const boost::system::error_code& e) {
    if (!e) self->wait_for_sessions(deadline);
  });
}

Server::Server(const ServerOptions& options) : state_(std::make_shared<State>(options)) {
  State& s = *state_;
  const auto [host, port] = proto::split_address(options.listen);
  boost::system::error_code ec;
  const auto address = asio::ip::make_address(host == "localhost" ? "127.0.0.1" : host, ec);
  if (ec) throw core::Error("cannot listen on " + options.listen + ": '" + host + "' is not an IP address");
  const tcp::endpoint endpoint(address, port);
  s.acceptor.open(endpoint.protocol(), ec);
  if (!ec) s.acceptor.set_option(tcp::acceptor::reuse_address(true), ec);
  if (!ec) s.acceptor.bind(endpoint, ec);
  if (!ec) s.acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) throw core::Error("cannot listen on " + options.listen + ": " + ec.message());
  s.accept();
}

Server::~Server() {
  state_->io.stop();
  state_->workers.join();
}

std::uint16_t Server::port() const { return state_->acceptor.local_endpoint().port(); }

void Server::run() {
  std::vector<std::thread> threads;
  for (unsigned i = 1; i < std::max(1u, state_->options.threads); ++i) threads.emplace_back([this] { state_->io.run(); });
  state_->io.run();
  for (auto& t : threads) t.join();
  state_->workers.join();
}

void Server::stop() {
  asio::post(state_->control, [s = state_] { s->stop(); });
}

std::string Server::metrics_text() const { return state_->metrics.prometheus_text(); }

}  // namespace convect::server
