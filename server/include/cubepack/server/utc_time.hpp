#pragma once
// Times as the API writes them: ISO 8601 UTC, whole seconds ("2026-12-13T21:04:05Z").
#include <string>

namespace cubepack::server {

/// The current time.
[[nodiscard]] std::string utcNow();

}  // namespace cubepack::server
