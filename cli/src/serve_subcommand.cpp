#include "cubepack/cli/serve_subcommand.hpp"

#include <CLI/CLI.hpp>

namespace cubepack {

CLI::App* addServeSubcommand(CLI::App& app, server::ServeOptions& o) {
  auto* serve = app.add_subcommand("serve", "Run the job server: REST API under /api, the status page at /, jobs run "
                                            "in submission order; log lines (JSON) on stderr");
  serve->add_option("--host", o.host, "Address to listen on; other than loopback only with --token")
      ->capture_default_str();
  serve->add_option("--port,-p", o.port, "TCP port; 0 picks a free one (see the \"listening\" log line)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  serve->add_option("--data,-d", o.data, "Data folder: jobs.db and jobs/<id>/")->capture_default_str();
  serve->add_option("--workers,-w", o.workers, "Jobs run at once")->check(CLI::Range(1, 256))->capture_default_str();
  serve->add_option("--cores", o.cores, "Cores the jobs share (workers x a job's threads stay within it; 0: all)")
      ->check(CLI::NonNegativeNumber);
  serve->add_option("--max-queued", o.max_queued, "Waiting jobs beyond which a submission gets 503")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  serve->add_option("--max-particles", o.limits.max_particles, "Largest particle count of a job")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  serve->add_option("--max-simulated-time", o.limits.max_simulated_time,
                    "Longest protocol a job may ask for: pour.max_time + vibration + relax.max_time (s)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  serve->add_option("--max-element-spheres", o.limits.max_element_spheres,
                    "Most element spheres of one job (particles x spheres per particle)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  serve->add_option("--max-memory", o.limits.max_memory_bytes, "Largest estimated memory of one job (bytes)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  serve->add_option("--max-sphere-steps", o.limits.max_sphere_steps,
                    "Largest estimated compute of one job: surface spheres x expected time steps")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  serve->add_option("--max-study-members", o.max_study_members, "Most members (jobs) of one study")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  serve->add_option("--max-body", o.limits.max_body_bytes, "Largest request body (bytes)")
      ->check(CLI::Range(std::size_t{1024}, std::size_t{1} << 30))
      ->capture_default_str();
  serve->add_option("--token", o.token, "Bearer token required on /api (but health); default $CUBEPACK_TOKEN");
  serve->add_option("--allow-host", o.allow_hosts,
                    "A name (or address) of this server that the Host header may give, besides loopback; repeatable")
      ->take_all();
  serve->add_option("--allow-origin", o.allow_origins,
                    "An origin (e.g. http://localhost:8888) whose pages may use the API across origins; repeatable")
      ->take_all();
  serve->add_option("--max-connections", o.connections.max_connections,
                    "Connections open at once; idle ones are closed first to make room")
      ->check(CLI::Range(std::size_t{8}, std::size_t{900}))
      ->capture_default_str();
  serve->add_option("--max-client-connections", o.connections.max_per_client,
                    "Connections open at once from one client address other than loopback")
      ->check(CLI::Range(std::size_t{1}, std::size_t{900}))
      ->capture_default_str();
  serve->add_option("--web", o.web, "Folder of the status page (default: the source tree's web/)");
  serve->add_option("--executor", o.executor, "Where jobs run: local (this machine's workers) or slurm (sbatch)")
      ->check(CLI::IsMember({"local", "slurm"}))
      ->capture_default_str();
  serve->add_option("--shared-dir", o.shared_dir,
                    "slurm: a folder the server and the nodes both see; jobs' folders go to DIR/jobs/, batch "
                    "scripts and Slurm's own output to DIR/slurm/");
  serve->add_option("--partition", o.slurm.partition, "slurm: the partition to submit to");
  serve->add_option("--sbatch-option", o.slurm.sbatch_options,
                    "slurm: an #SBATCH line for every job, e.g. --sbatch-option=--account=phys; repeatable")
      ->take_all();
  serve->add_option("--slurm-setup", o.slurm.setup_lines,
                    "slurm: a shell line each job runs first, e.g. \"module load hdf5\"; repeatable")
      ->take_all();
  serve->add_option("--slurm-poll", o.slurm_poll, "slurm: seconds between squeue calls (one for all jobs)")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  serve->add_option("--cubepack-path", o.slurm.cubepack,
                    "slurm: the cubepack executable as the nodes see it (default: this one)");
  return serve;
}

}  // namespace cubepack
