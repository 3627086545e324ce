#pragma once
// The job server (docs/architecture.md, "The server's API"). Listens on 127.0.0.1 unless
// told otherwise, and anywhere else only with a bearer token. SIGTERM or SIGINT stops it gracefully: the
// running jobs checkpoint and go on at the next start on the same data folder.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cubepack/cluster/batch_script.hpp"
#include "cubepack/jobs/job_submission.hpp"
#include "cubepack/server/connection_registry.hpp"

namespace cubepack::server {

struct ServeOptions {
  std::string host = "127.0.0.1";          ///< address to listen on
  int port = 8080;                         ///< TCP port; 0: a free one (logged in the "listening" line)
  std::filesystem::path data = "cubepack-data";  ///< jobs.db and jobs/<id>/
  int workers = 1;                         ///< jobs run at once (-)
  int cores = 0;                           ///< cores the jobs share (-); 0: all of the machine's
  std::size_t max_queued = 100;            ///< waiting jobs beyond which submissions get 503 (-)
  std::optional<std::string> token;        ///< bearer token; default $CUBEPACK_TOKEN
  std::filesystem::path web;               ///< the page's folder; default the source tree's web/
  SubmissionLimits limits;
  int max_study_members = 500;             ///< members of one study (-)
  std::vector<std::string> allow_hosts;    ///< Host names (or addresses) of this server besides loopback
  std::vector<std::string> allow_origins;  ///< origins whose pages may use the API (CORS); none by default
  ConnectionLimits connections;            ///< connections at once, per client, and their timeouts
  std::string executor = "local";          ///< "local": this machine's workers; "slurm": sbatch to a cluster
  std::filesystem::path shared_dir;        ///< slurm: a folder the server and the nodes both see (jobs/, slurm/)
  cluster::BatchSettings slurm;            ///< slurm: partition, #SBATCH options, set-up lines, cubepack's path
  double slurm_poll = 5;                   ///< slurm: seconds between squeue calls
};

/// Run the server until SIGTERM/SIGINT; returns the exit code (2 for bad options, 1 if it cannot start).
int runServer(ServeOptions options);

}  // namespace cubepack::server
