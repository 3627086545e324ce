#pragma once
// Job ids: random version-4 UUIDs, so ids are not guessable from one another and never collide across restarts.
#include <string>
#include <string_view>

namespace cubepack::server {

/// A new random id, e.g. "3f2b8c1e-9d4a-4f6b-8a2e-1c5d7e9f0a1b".
[[nodiscard]] std::string newJobId();

/// True for the lower-case 8-4-4-4-12 hex form newJobId writes; anything else is no job (and no path).
[[nodiscard]] bool isJobId(std::string_view text);

}  // namespace cubepack::server
