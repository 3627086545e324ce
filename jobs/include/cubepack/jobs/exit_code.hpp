#pragma once
// The exit codes of the cubepack executable (docs/architecture.md, "The executable"), which the server and a
// cluster's job scripts read too: 2 (bad input) is final, 1 (a failure) may be worth a retry.
namespace cubepack {

enum ExitCode : int { kExitOk = 0, kExitFailure = 1, kExitBadInput = 2 };

}  // namespace cubepack
