#pragma once
// The server's open connections and the limits on them: how many at once, how many from one client
// address that is not loopback, and how long a client may take over its request. A connection is idle while
// it waits for a request or is still sending its request line and headers, busy while it is served. When a
// limit is reached, the oldest idle connection (of that client, or of anyone) is closed to make room, so
// clients that open connections and send nothing never keep others out; only when every connection is busy
// is a new one refused.
#include <chrono>
#include <cstdint>
#include <list>
#include <mutex>
#include <string>

namespace cubepack::server {

struct ConnectionLimits {
  std::size_t max_connections = 800;     ///< open at once (-)
  std::size_t max_per_client = 64;       ///< from one client address other than loopback (-)
  std::chrono::milliseconds header_timeout{5000};  ///< to send a request's line and headers, from its first byte
  std::chrono::milliseconds idle_timeout{5000};    ///< a kept-alive connection waits this long for the next request
  std::chrono::milliseconds io_timeout{5000};      ///< longest wait for one read or write while a request is served
};

class ConnectionRegistry {
 public:
  explicit ConnectionRegistry(ConnectionLimits limits) : limits_(limits) {}

  /// Take a new connection on socket `fd` from `client`, closing idle ones (shutdown, their owners then end
  /// them) to make room; 0 when there is no room, else the connection's id (idle).
  std::uint64_t admit(int fd, const std::string& client, bool loopback);
  /// The connection has its request's headers (busy) or waits for the next request (idle).
  void setBusy(std::uint64_t id, bool busy);
  /// The connection has ended (its socket is about to be closed).
  void remove(std::uint64_t id);

  [[nodiscard]] std::size_t open() const;
  /// Idle connections closed to make room, and connections refused, since the start.
  [[nodiscard]] std::size_t evicted() const;
  [[nodiscard]] std::size_t refused() const;
  [[nodiscard]] const ConnectionLimits& limits() const { return limits_; }

 private:
  struct Entry {
    std::uint64_t id;
    int fd;
    std::string client;
    bool loopback;
    bool busy = false;
    bool evicted = false;
    std::chrono::steady_clock::time_point idle_since;
  };
  /// Close the oldest idle connection (of `client` when given); false when there is none.
  bool evictOldestIdle(const std::string* client);

  ConnectionLimits limits_;
  mutable std::mutex mutex_;
  std::list<Entry> entries_;
  std::size_t live_ = 0;  ///< entries not evicted
  std::uint64_t next_id_ = 1;
  std::size_t evicted_ = 0;
  std::size_t refused_ = 0;
};

}  // namespace cubepack::server
