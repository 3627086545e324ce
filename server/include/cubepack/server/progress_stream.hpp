#pragma once
// A job's progress stream on the wire: NDJSON (one record a line) or Server-Sent Events (event: progress with
// id: seq, then event: end with the status), from the first record or after the one a reconnecting client
// names (Last-Event-ID, or ?after=n for clients that cannot set headers).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cubepack/server/progress_hub.hpp"

namespace httplib {
struct Request;
struct Response;
}  // namespace httplib

namespace cubepack::server {

struct ProgressRequest {
  bool sse = false;  ///< the client asked for text/event-stream
  long next = 0;     ///< the first record to send
};

/// What a progress request asks for; nullopt with `bad` set to the offending header or parameter.
[[nodiscard]] std::optional<ProgressRequest> parseProgressRequest(const httplib::Request& req, std::string& bad);

/// Follow a live channel from `request.next` until the job ends or the client leaves.
void streamLiveProgress(httplib::Response& res, std::shared_ptr<ProgressChannel> channel, ProgressRequest request);

/// The records of a job that no longer runs, and with SSE its end event when `end_status` is given.
void sendRecordedProgress(httplib::Response& res, const std::vector<nlohmann::json>& records, ProgressRequest request,
                          const std::optional<std::string>& end_status);

}  // namespace cubepack::server
