#pragma once
// The options of `cubepack serve` on the command line (the server itself is server/run_server.hpp).
#include "cubepack/server/run_server.hpp"

namespace CLI {
class App;
}

namespace cubepack {

/// Register `serve` and its options on the executable's command line.
CLI::App* addServeSubcommand(CLI::App& app, server::ServeOptions& options);

}  // namespace cubepack
