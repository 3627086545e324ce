#pragma once
// httplib's server with bounded connections: each connection gets a thread of its own at once (the pool
// grows up to the connection limit), the ConnectionRegistry decides which connections stay open, a
// request's line and headers must arrive within the header timeout, and the listening socket lets many
// connections wait to be accepted. httplib reads and writes the requests and routes them as before.
#include <httplib.h>

#include "cubepack/server/connection_registry.hpp"

namespace cubepack::server {

class LimitedHttpServer : public httplib::Server {
 public:
  explicit LimitedHttpServer(ConnectionLimits limits);

  [[nodiscard]] ConnectionRegistry& connections() { return connections_; }

  /// After binding: let `backlog` connections wait to be accepted (httplib listens with a backlog of 5).
  void widenBacklog(int backlog);

  /// Close the connection once the response being made on this thread is sent (for a request refused before
  /// its body was read, whose unread bytes must not be taken for the next request).
  static void closeAfterResponse();

 private:
  bool process_and_close_socket(socket_t sock) override;

  ConnectionRegistry connections_;
};

}  // namespace cubepack::server
