#include "limited_http_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
#include <atomic>
#include <algorithm>

namespace cubepack::server {

namespace {

using Clock = std::chrono::steady_clock;

thread_local bool close_after_response = false;

/// A pool that starts a thread whenever a task would otherwise wait, up to `max_threads`; threads idle for
/// a while end. A connection keeps its thread until it closes, so the pool holds one per open connection.
class GrowingThreadPool : public httplib::TaskQueue {
 public:
  explicit GrowingThreadPool(std::size_t max_threads) : max_threads_(max_threads) {}

  void enqueue(std::function<void()> fn) override {
    std::lock_guard lock(mutex_);
    tasks_.push_back(std::move(fn));
    if (tasks_.size() > idle_ && threads_ < max_threads_) {
      ++threads_;
      std::thread([this] { run(); }).detach();
    } else {
      wake_.notify_one();
    }
  }

  void shutdown() override {
    std::unique_lock lock(mutex_);
    stopping_ = true;
    wake_.notify_all();
    ended_.wait(lock, [&] { return threads_ == 0; });
  }

 private:
  void run() {
    std::unique_lock lock(mutex_);
    for (;;) {
      ++idle_;
      const bool woken = wake_.wait_for(lock, std::chrono::seconds(30), [&] { return stopping_ || !tasks_.empty(); });
      --idle_;
      if (tasks_.empty() && (stopping_ || !woken)) break;
      if (tasks_.empty()) continue;
      auto task = std::move(tasks_.front());
      tasks_.pop_front();
      lock.unlock();
      task();
      lock.lock();
    }
    --threads_;
    ended_.notify_all();
  }

  const std::size_t max_threads_;
  std::mutex mutex_;
  std::condition_variable wake_, ended_;
  std::deque<std::function<void()>> tasks_;
  std::size_t threads_ = 0, idle_ = 0;
  bool stopping_ = false;
};

/// Waits for `events` on `fd` until `deadline` (in slices, so that a stopping server or a closed
/// connection is noticed); true when they came.
bool waitFor(int fd, short events, Clock::time_point deadline, const std::atomic<socket_t>* listener = nullptr) {
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) return false;
    pollfd p{fd, events, 0};
    const int n = ::poll(&p, 1, static_cast<int>(std::min<long long>(left, 200)));
    if (n > 0) return true;
    if (n < 0 && errno != EINTR) return false;
    if (listener && *listener == INVALID_SOCKET) return false;
  }
}

/// One connection's socket as httplib's Stream: buffered reads that end at the request's deadline, writes
/// that wait at most the I/O timeout.
class ConnectionStream : public httplib::Stream {
 public:
  ConnectionStream(int fd, const ConnectionLimits& limits) : fd_(fd), limits_(limits) {}

  /// Reads of the request line and headers end at `deadline`; later ones wait at most the I/O timeout each.
  void setHeaderDeadline(std::optional<Clock::time_point> deadline) {
    header_deadline_ = deadline;
    header_timed_out_ = false;
  }
  /// The request line and headers did not come in time.
  [[nodiscard]] bool headerTimedOut() const { return header_timed_out_; }
  [[nodiscard]] bool hasBufferedBytes() const { return begin_ < end_; }
  /// Forget what was read past the last request: requests are not pipelined, and the rest of a request
  /// httplib could not parse must not be taken for the next one.
  void discardBuffered() { begin_ = end_ = 0; }

  bool is_readable() const override { return hasBufferedBytes() || waitFor(fd_, POLLIN, readDeadline()); }

  bool is_writable() const override {
    pollfd p{fd_, POLLOUT, 0};
    if (::poll(&p, 1, static_cast<int>(limits_.io_timeout.count())) <= 0 || (p.revents & (POLLERR | POLLHUP)))
      return false;
    // A peer that has hung up shows as readable with nothing to read.
    char byte;
    const ssize_t n = ::recv(fd_, &byte, 1, MSG_PEEK | MSG_DONTWAIT);
    return n != 0;
  }

  ssize_t read(char* ptr, size_t size) override {
    if (!hasBufferedBytes()) {
      if (!waitFor(fd_, POLLIN, readDeadline())) {
        header_timed_out_ = header_deadline_.has_value();
        return -1;
      }
      ssize_t n;
      do n = ::recv(fd_, buffer_.data(), buffer_.size(), 0);
      while (n < 0 && errno == EINTR);
      if (n <= 0) return n;
      begin_ = 0;
      end_ = static_cast<std::size_t>(n);
    }
    const std::size_t count = std::min(size, end_ - begin_);
    std::copy_n(buffer_.data() + begin_, count, ptr);
    begin_ += count;
    return static_cast<ssize_t>(count);
  }

  ssize_t write(const char* ptr, size_t size) override {
    std::size_t sent = 0;
    while (sent < size) {
      if (!waitFor(fd_, POLLOUT, Clock::now() + limits_.io_timeout)) return sent > 0 ? static_cast<ssize_t>(sent) : -1;
      const ssize_t n = ::send(fd_, ptr + sent, size - sent, MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return sent > 0 ? static_cast<ssize_t>(sent) : -1;
      sent += static_cast<std::size_t>(n);
    }
    return static_cast<ssize_t>(sent);
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override { address(true, ip, port); }
  void get_local_ip_and_port(std::string& ip, int& port) const override { address(false, ip, port); }
  socket_t socket() const override { return fd_; }

 private:
  Clock::time_point readDeadline() const {
    const auto each = Clock::now() + limits_.io_timeout;
    return header_deadline_ ? std::min(*header_deadline_, each) : each;
  }

  void address(bool remote, std::string& ip, int& port) const {
    sockaddr_storage storage{};
    socklen_t length = sizeof storage;
    auto* a = reinterpret_cast<sockaddr*>(&storage);
    if ((remote ? ::getpeername(fd_, a, &length) : ::getsockname(fd_, a, &length)) != 0) return;
    char text[INET6_ADDRSTRLEN] = {};
    if (storage.ss_family == AF_INET) {
      const auto* v4 = reinterpret_cast<const sockaddr_in*>(&storage);
      inet_ntop(AF_INET, &v4->sin_addr, text, sizeof text);
      port = ntohs(v4->sin_port);
    } else if (storage.ss_family == AF_INET6) {
      const auto* v6 = reinterpret_cast<const sockaddr_in6*>(&storage);
      inet_ntop(AF_INET6, &v6->sin6_addr, text, sizeof text);
      port = ntohs(v6->sin6_port);
    }
    ip = text;
  }

  int fd_;
  const ConnectionLimits& limits_;
  std::optional<Clock::time_point> header_deadline_;
  bool header_timed_out_ = false;
  std::array<char, 4096> buffer_{};
  std::size_t begin_ = 0, end_ = 0;
};

bool isLoopbackAddress(const std::string& ip) {
  return ip.rfind("127.", 0) == 0 || ip == "::1" || ip.rfind("::ffff:127.", 0) == 0;
}

void refuse(int fd) {
  static constexpr char kBody[] =
      "{\"error\": \"too many connections: every connection of this server is in use; try again shortly\"}\n";
  const std::string response = "HTTP/1.1 503 Service Unavailable\r\nContent-Type: application/json; charset=utf-8\r\n"
                               "Retry-After: 1\r\nConnection: close\r\nContent-Length: " +
                               std::to_string(sizeof kBody - 1) + "\r\n\r\n" + kBody;
  [[maybe_unused]] const ssize_t n = ::send(fd, response.data(), response.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
}

}  // namespace

LimitedHttpServer::LimitedHttpServer(ConnectionLimits limits) : connections_(limits) {
  // Every connection has its thread at once; a few more answer the connections refused for lack of room.
  const std::size_t threads = limits.max_connections + 16;
  new_task_queue = [threads] { return new GrowingThreadPool(threads); };
}

void LimitedHttpServer::widenBacklog(int backlog) {
  const socket_t sock = svr_sock_;
  if (sock != INVALID_SOCKET) ::listen(sock, backlog);  // on a listening socket: only the backlog changes
}

void LimitedHttpServer::closeAfterResponse() { close_after_response = true; }

bool LimitedHttpServer::process_and_close_socket(socket_t sock) {
  const auto& limits = connections_.limits();
  ConnectionStream stream(sock, limits);
  std::string client;
  int port = 0;
  stream.get_remote_ip_and_port(client, port);
  // select() in httplib cannot watch a descriptor past FD_SETSIZE: such a connection is refused.
  const std::uint64_t id = sock < FD_SETSIZE ? connections_.admit(sock, client, isLoopbackAddress(client)) : 0;
  bool ok = false;
  if (id == 0) {
    refuse(sock);
  } else {
    for (std::size_t served = 0;; ++served) {
      // Wait for the next request (keep-alive), then give it the header deadline from its first byte.
      stream.discardBuffered();
      if (!waitFor(sock, POLLIN, Clock::now() + limits.idle_timeout, &svr_sock_)) break;
      if (svr_sock_ == INVALID_SOCKET) break;
      stream.setHeaderDeadline(Clock::now() + limits.header_timeout);
      close_after_response = false;
      bool connection_closed = false;
      const bool last = served + 1 >= keep_alive_max_count_;
      ok = process_request(stream, last, connection_closed, [&](httplib::Request& req) {
        // A request with neither Content-Length nor Transfer-Encoding has no body (RFC 9112 6.3); httplib
        // would read one until the connection closes.
        if (!req.has_header("Content-Length") && !req.has_header("Transfer-Encoding")) req.set_header("Content-Length", "0");
        stream.setHeaderDeadline(std::nullopt);
        connections_.setBusy(id, true);
      });
      connections_.setBusy(id, false);
      if (!ok || connection_closed || last || close_after_response || stream.headerTimedOut()) break;
    }
    connections_.remove(id);
  }
  ::shutdown(sock, SHUT_RDWR);
  ::close(sock);
  return ok;
}

}  // namespace cubepack::server
