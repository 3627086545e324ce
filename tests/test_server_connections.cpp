// Many connections that send nothing, or half a request, do not keep the server from answering: each
// connection has its own thread, a request's headers must come within the header timeout, and when the
// server is full the oldest idle connections are closed to make room.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>

#include "cubepack/server/connection_registry.hpp"
#include "server_support.hpp"

namespace {

using namespace server_support;
using Clock = std::chrono::steady_clock;

/// A TCP connection to 127.0.0.1:port (-1 when it failed).
int connectTo(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

/// True when the server has closed the connection (within `wait`).
bool closedByServer(int fd, std::chrono::milliseconds wait) {
  pollfd p{fd, POLLIN, 0};
  if (poll(&p, 1, static_cast<int>(wait.count())) <= 0) return false;
  char buffer[4096];
  for (;;) {
    const ssize_t n = recv(fd, buffer, sizeof buffer, MSG_DONTWAIT);
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK)) return true;
    if (n < 0) return false;
  }
}

/// Seconds a fresh connection takes to get GET /api/health answered, and the answer.
std::pair<double, json> timedHealth(const ServerProcess& server) {
  auto c = server.client();
  const auto start = Clock::now();
  auto r = c.Get("/api/health");
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return {seconds, r && r->status == 200 ? parseBody(r) : json()};
}

class ServerConnections : public ::testing::Test {
 protected:
  void SetUp() override { data_ = freshFolder("cubepack-server-connections") / "data"; }
  void TearDown() override {
    for (const int fd : fds_) close(fd);
    fs::remove_all(data_.parent_path());
  }
  /// Open `count` connections; the first `half` send half a request.
  void openIdle(int port, int count, int half) {
    for (int i = 0; i < count; ++i) {
      const int fd = connectTo(port);
      ASSERT_GE(fd, 0) << "connection " << i;
      if (i < half) {
        const std::string part = "GET /api/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Waiting: ";
        ASSERT_EQ(send(fd, part.data(), part.size(), MSG_NOSIGNAL), static_cast<ssize_t>(part.size()));
      }
      fds_.push_back(fd);
    }
  }
  fs::path data_;
  std::vector<int> fds_;
};

TEST_F(ServerConnections, HealthAnswersWithinASecondWhile500IdleAndHalfSentConnectionsAreOpen) {
  ServerProcess server(data_);
  ASSERT_TRUE(server.listening());
  openIdle(server.port(), 500, 250);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the server has taken them all
  double worst = 0;
  json health;
  for (int i = 0; i < 5; ++i) {
    const auto [seconds, answer] = timedHealth(server);
    ASSERT_TRUE(answer.is_object()) << "health did not answer";
    worst = std::max(worst, seconds);
    health = answer;
  }
  std::cout << "health with 500 idle connections open: worst of 5 " << worst * 1000 << " ms; the server counts "
            << health["connections"] << " connections\n";
  EXPECT_LT(worst, 1.0);
  EXPECT_GE(health["connections"].get<int>(), 500) << "the idle connections were closed, not served alongside";
}

TEST_F(ServerConnections, AFullServerClosesTheOldestIdleConnectionsToMakeRoom) {
  ServerProcess server(data_, {"--max-connections", "50"});
  ASSERT_TRUE(server.listening());
  openIdle(server.port(), 150, 75);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto [seconds, health] = timedHealth(server);
  ASSERT_TRUE(health.is_object());
  EXPECT_LT(seconds, 1.0);
  EXPECT_LE(health["connections"].get<int>(), 50);
  // The first ones opened were closed to make room for the later ones.
  EXPECT_TRUE(closedByServer(fds_.front(), std::chrono::milliseconds(500)));
}

TEST_F(ServerConnections, AHeaderSentByteByByteIsCutAtTheHeaderTimeout) {
  ServerProcess server(data_);
  ASSERT_TRUE(server.listening());
  const int fd = connectTo(server.port());
  ASSERT_GE(fd, 0);
  fds_.push_back(fd);
  const auto start = Clock::now();
  const std::string header = "GET /api/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: " + std::string(200, 'a');
  bool closed = false;
  for (std::size_t i = 0; i < header.size() && !closed; ++i) {
    if (send(fd, &header[i], 1, MSG_NOSIGNAL) != 1) closed = true;
    else closed = closedByServer(fd, std::chrono::milliseconds(100));
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_TRUE(closed) << "a header trickled for " << seconds << " s was not cut";
  EXPECT_GT(seconds, 4.0);
  EXPECT_LT(seconds, 8.0);
}

TEST(ConnectionRegistry, CapsEachRemoteClientAndClosesIdleOnesFirst) {
  cubepack::server::ConnectionLimits limits;
  limits.max_connections = 4;
  limits.max_per_client = 2;
  cubepack::server::ConnectionRegistry registry(limits);
  int pair[6][2];
  for (auto& p : pair) ASSERT_EQ(socketpair(AF_UNIX, SOCK_STREAM, 0, p), 0);
  const auto a1 = registry.admit(pair[0][0], "192.0.2.1", false);
  const auto a2 = registry.admit(pair[1][0], "192.0.2.1", false);
  ASSERT_NE(a1, 0u);
  ASSERT_NE(a2, 0u);
  registry.setBusy(a2, true);
  // A third from the same client: its idle one (a1) is closed to make room; the busy one stays.
  const auto a3 = registry.admit(pair[2][0], "192.0.2.1", false);
  EXPECT_NE(a3, 0u);
  EXPECT_TRUE(closedByServer(pair[0][1], std::chrono::milliseconds(100)));
  EXPECT_FALSE(closedByServer(pair[1][1], std::chrono::milliseconds(10)));
  registry.setBusy(a3, true);
  // Both of that client's connections are busy now: a fourth is refused; another client still gets in.
  EXPECT_EQ(registry.admit(pair[3][0], "192.0.2.1", false), 0u);
  EXPECT_NE(registry.admit(pair[3][0], "192.0.2.2", false), 0u);
  // Loopback clients have no cap of their own, only the server's.
  EXPECT_NE(registry.admit(pair[4][0], "127.0.0.1", true), 0u);
  EXPECT_EQ(registry.open(), 4u);
  EXPECT_EQ(registry.evicted(), 1u);
  EXPECT_EQ(registry.refused(), 1u);
  registry.remove(a1);
  EXPECT_EQ(registry.open(), 4u);  // a1 was already counted out
  for (auto& p : pair) {
    close(p[0]);
    close(p[1]);
  }
}

}  // namespace
