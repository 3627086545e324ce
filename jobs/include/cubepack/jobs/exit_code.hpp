#pragma once
// The exit codes of the cubepack executable (docs/architecture.md, "The executable"), which the server and a
// cluster's job scripts read too: 2 (bad input) is final, 1 (a failure) may be worth a retry.
namespace cubepack {

/// kExitStopped (128 + SIGTERM, as a shell reports a process ended by SIGTERM): `cubepack run` was asked to
/// stop, wrote a checkpoint, and goes on with `cubepack run --resume`.
enum ExitCode : int { kExitOk = 0, kExitFailure = 1, kExitBadInput = 2, kExitStopped = 143 };

}  // namespace cubepack
