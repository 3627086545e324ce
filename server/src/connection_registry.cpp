#include "cubepack/server/connection_registry.hpp"

#include <sys/socket.h>

#include <algorithm>

namespace cubepack::server {

std::uint64_t ConnectionRegistry::admit(int fd, const std::string& client, bool loopback) {
  std::lock_guard lock(mutex_);
  if (!loopback) {
    const auto from_client = static_cast<std::size_t>(std::count_if(
        entries_.begin(), entries_.end(), [&](const Entry& e) { return !e.evicted && e.client == client; }));
    if (from_client >= limits_.max_per_client && !evictOldestIdle(&client)) {
      ++refused_;
      return 0;
    }
  }
  if (live_ >= limits_.max_connections && !evictOldestIdle(nullptr)) {
    ++refused_;
    return 0;
  }
  const std::uint64_t id = next_id_++;
  entries_.push_back(Entry{id, fd, client, loopback, false, false, std::chrono::steady_clock::now()});
  ++live_;
  return id;
}

bool ConnectionRegistry::evictOldestIdle(const std::string* client) {
  auto oldest = entries_.end();
  for (auto it = entries_.begin(); it != entries_.end(); ++it) {
    if (it->busy || it->evicted || (client && it->client != *client)) continue;
    if (oldest == entries_.end() || it->idle_since < oldest->idle_since) oldest = it;
  }
  if (oldest == entries_.end()) return false;
  // The owner still holds the socket open: shutting it down makes its next read end, and the owner closes it.
  ::shutdown(oldest->fd, SHUT_RDWR);
  oldest->evicted = true;
  --live_;
  ++evicted_;
  return true;
}

void ConnectionRegistry::setBusy(std::uint64_t id, bool busy) {
  std::lock_guard lock(mutex_);
  for (auto& e : entries_)
    if (e.id == id) {
      e.busy = busy;
      if (!busy) e.idle_since = std::chrono::steady_clock::now();
      return;
    }
}

void ConnectionRegistry::remove(std::uint64_t id) {
  std::lock_guard lock(mutex_);
  for (auto it = entries_.begin(); it != entries_.end(); ++it)
    if (it->id == id) {
      if (!it->evicted) --live_;
      entries_.erase(it);
      return;
    }
}

std::size_t ConnectionRegistry::open() const {
  std::lock_guard lock(mutex_);
  return live_;
}

std::size_t ConnectionRegistry::evicted() const {
  std::lock_guard lock(mutex_);
  return evicted_;
}

std::size_t ConnectionRegistry::refused() const {
  std::lock_guard lock(mutex_);
  return refused_;
}

}  // namespace cubepack::server
