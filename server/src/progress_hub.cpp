#include "cubepack/server/progress_hub.hpp"

namespace cubepack::server {

void ProgressChannel::publish(long seq, std::string record_json) {
  {
    std::lock_guard lock(mutex_);
    if (closed_ || seq != static_cast<long>(records_.size())) return;
    records_.push_back(std::move(record_json));
  }
  changed_.notify_all();
}

void ProgressChannel::close(std::optional<std::string> status) {
  {
    std::lock_guard lock(mutex_);
    if (closed_) return;
    closed_ = true;
    end_status_ = std::move(status);
  }
  changed_.notify_all();
}

ProgressChannel::Batch ProgressChannel::waitFrom(std::size_t next, std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return closed_ || records_.size() > next; });
  Batch batch;
  for (std::size_t i = next; i < records_.size(); ++i) batch.records.push_back(records_[i]);
  batch.closed = closed_;
  batch.end_status = end_status_;
  return batch;
}

std::shared_ptr<ProgressChannel> ProgressHub::open(const std::string& id) {
  std::lock_guard lock(mutex_);
  auto& channel = channels_[id];
  if (!channel) channel = std::make_shared<ProgressChannel>();
  return channel;
}

std::shared_ptr<ProgressChannel> ProgressHub::find(const std::string& id) {
  std::lock_guard lock(mutex_);
  const auto it = channels_.find(id);
  return it == channels_.end() ? nullptr : it->second;
}

void ProgressHub::close(const std::string& id, std::optional<std::string> status) {
  std::shared_ptr<ProgressChannel> channel;
  {
    std::lock_guard lock(mutex_);
    const auto it = channels_.find(id);
    if (it == channels_.end()) return;
    channel = it->second;
    channels_.erase(it);
  }
  channel->close(std::move(status));
}

void ProgressHub::closeAll() {
  std::map<std::string, std::shared_ptr<ProgressChannel>> channels;
  {
    std::lock_guard lock(mutex_);
    channels.swap(channels_);
  }
  for (auto& [id, channel] : channels) channel->close(std::nullopt);
}

}  // namespace cubepack::server
