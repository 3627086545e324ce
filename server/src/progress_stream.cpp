#include "cubepack/server/progress_stream.hpp"

#include <httplib.h>

#include <chrono>

namespace cubepack::server {

namespace {

// How long a progress stream waits for a record before it looks whether its watcher is still there.
constexpr auto kStreamPoll = std::chrono::milliseconds(1000);
// Longest silence on an SSE stream before a comment line is sent.
constexpr auto kHeartbeat = std::chrono::seconds(15);

/// A non-negative integer from a header or parameter, or nullopt when it is not one.
std::optional<long> parseCount(const std::string& text) {
  if (text.empty() || text.size() > 18) return std::nullopt;
  long value = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    value = value * 10 + (c - '0');
  }
  return value;
}

/// One progress record in the stream's framing.
std::string frame(const std::string& record, long seq, bool sse) {
  if (!sse) return record + "\n";
  return "id: " + std::to_string(seq) + "\nevent: progress\ndata: " + record + "\n\n";
}

std::string endFrame(const std::string& status) {
  return "event: end\ndata: " + nlohmann::json{{"status", status}}.dump() + "\n\n";
}

const char* streamType(bool sse) { return sse ? "text/event-stream" : "application/x-ndjson"; }

void setStreamHeaders(httplib::Response& res) {
  res.set_header("Cache-Control", "no-cache");
  res.set_header("X-Accel-Buffering", "no");  // a reverse proxy passes records on as they come
}

}  // namespace

std::optional<ProgressRequest> parseProgressRequest(const httplib::Request& req, std::string& bad) {
  ProgressRequest request;
  request.sse = req.get_header_value("Accept").find("text/event-stream") != std::string::npos;
  std::optional<std::pair<std::string, std::string>> after;
  if (req.has_header("Last-Event-ID")) after = {"Last-Event-ID", req.get_header_value("Last-Event-ID")};
  else if (req.has_param("after")) after = {"after", req.get_param_value("after")};
  if (after) {
    const auto seq = parseCount(after->second);
    if (!seq) {
      bad = after->first;
      return std::nullopt;
    }
    request.next = *seq + 1;
  }
  return request;
}

void streamLiveProgress(httplib::Response& res, std::shared_ptr<ProgressChannel> channel, ProgressRequest request) {
  struct Watch {
    std::shared_ptr<ProgressChannel> channel;
    long next;
    std::chrono::steady_clock::time_point last_write;
  };
  auto watch = std::make_shared<Watch>(Watch{std::move(channel), request.next, std::chrono::steady_clock::now()});
  const bool sse = request.sse;
  setStreamHeaders(res);
  res.status = 200;
  res.set_chunked_content_provider(streamType(sse), [watch, sse](std::size_t, httplib::DataSink& sink) {
    const auto batch = watch->channel->waitFrom(static_cast<std::size_t>(watch->next), kStreamPoll);
    const auto now = std::chrono::steady_clock::now();
    std::string out;
    for (const auto& record : batch.records) out += frame(record, watch->next++, sse);
    if (batch.closed) {
      if (sse && batch.end_status) out += endFrame(*batch.end_status);
      if (!out.empty() && !sink.write(out.data(), out.size())) return false;
      sink.done();
      return true;
    }
    if (!out.empty()) {
      watch->last_write = now;
      return sink.write(out.data(), out.size());
    }
    // Nothing new. An SSE comment now and then finds a watcher that has gone (the write fails) while a
    // job waits in the queue, and keeps proxies from timing the stream out; NDJSON has no comments.
    if (sse && now - watch->last_write >= kHeartbeat) {
      watch->last_write = now;
      static constexpr char kComment[] = ": waiting\n\n";
      return sink.write(kComment, sizeof kComment - 1);
    }
    return sink.is_writable();
  });
}

void sendRecordedProgress(httplib::Response& res, const std::vector<nlohmann::json>& records, ProgressRequest request,
                          const std::optional<std::string>& end_status) {
  std::string body;
  for (long seq = request.next; seq < static_cast<long>(records.size()); ++seq)
    body += frame(records[seq].dump(), seq, request.sse);
  if (request.sse && end_status) body += endFrame(*end_status);
  setStreamHeaders(res);
  res.status = 200;
  res.set_content(body, streamType(request.sse));
}

}  // namespace cubepack::server
