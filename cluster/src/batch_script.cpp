#include "cubepack/cluster/batch_script.hpp"

#include <cctype>
#include <sstream>

#include "cubepack/cluster/task_outcome.hpp"
#include "cubepack/jobs/result_files.hpp"

namespace cubepack::cluster {

namespace {

/// A word for bash in single quotes.
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// A job name Slurm shows without surprises.
std::string safeName(const std::string& name) {
  std::string out;
  for (const char c : name) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.' || c == '=') ? c : '_';
  return out.empty() ? "job" : out;
}

}  // namespace

std::string arrayOption(std::size_t n, int at_once) {
  std::ostringstream option;
  option << "--array=0-" << (n == 0 ? 0 : n - 1);
  if (at_once > 0) option << "%" << at_once;
  return option.str();
}

namespace {

/// The #SBATCH lines and set-up every script starts with.
void writeHeader(std::ostringstream& s, const BatchSettings& settings, const std::string& name, int threads,
                 const std::filesystem::path& log_dir) {
  s << "#!/bin/bash\n";
  s << "#SBATCH --job-name=" << safeName("cubepack-" + name) << "\n";
  s << "#SBATCH --ntasks=1\n";
  if (threads > 0) s << "#SBATCH --cpus-per-task=" << threads << "\n";
  else s << "#SBATCH --exclusive\n";
  // Requeued after a node failure or preemption; the script's log is kept across attempts.
  s << "#SBATCH --requeue\n";
  s << "#SBATCH --open-mode=append\n";
  s << "#SBATCH --output=" << log_dir.string() << "/slurm-%A_%a.out\n";
  if (settings.partition) s << "#SBATCH --partition=" << *settings.partition << "\n";
  for (const auto& option : settings.sbatch_options) s << "#SBATCH " << option << "\n";
  s << "set -u\n";
  for (const auto& line : settings.setup_lines) s << line << "\n";
}

}  // namespace

std::string collectScript(const BatchSettings& settings, const std::string& name, const std::filesystem::path& study_dir,
                          const std::filesystem::path& log_dir) {
  std::ostringstream s;
  writeHeader(s, settings, name + "-collect", 1, log_dir);
  s << "exec " << quoted(settings.cubepack.string()) << " study --resume " << quoted(study_dir.string())
    << " --parallel 1\n";
  return s.str();
}

std::string batchScript(const BatchSettings& settings, const std::string& name, const std::vector<BatchTask>& tasks,
                        int threads, const std::filesystem::path& log_dir) {
  std::ostringstream s;
  writeHeader(s, settings, name, threads, log_dir);
  s << "folders=(";
  for (const auto& t : tasks) s << " " << quoted(t.folder.string());
  s << " )\n";
  s << "modes=(";
  for (const auto& t : tasks) {
    std::string mode = t.pour_only ? "--pour-only" : t.pour_from ? "--pour-from=" + t.pour_from->string() : "-";
    s << " " << quoted(mode);
  }
  s << " )\n";
  s << "task=${SLURM_ARRAY_TASK_ID:-0}\n";
  s << "folder=${folders[$task]}\n";
  s << "mode=${modes[$task]}\n";
  s << "cd \"$folder\" || exit 1\n";
  s << "exec >>" << kTaskLog << " 2>&1\n";
  s << "echo \"" << kAttemptStarted << " $(date -u +%Y-%m-%dT%H:%M:%SZ) job ${SLURM_JOB_ID:-?} on ${SLURMD_NODENAME:-?} restart ${SLURM_RESTART_COUNT:-0}\" >>" << kExitRecord << "\n";
  s << "threads=${SLURM_CPUS_PER_TASK:-${SLURM_CPUS_ON_NODE:-1}}\n";
  s << "cubepack=" << quoted(settings.cubepack.string()) << "\n";
  // A task requeued after its job had finished (killed while recording its end) does not run it again.
  s << "if [ \"$mode\" != --pour-only ] && [ -f " << result_file::kSummary << " ] && [ -f " << result_file::kResult
    << " ]; then\n";
  s << "  echo \"cubepack-slurm: already finished (" << result_file::kSummary << " is there)\"\n";
  s << "  true &\n";
  s << "elif [ -f " << result_file::kCheckpoint << " ]; then\n";
  s << "  echo \"cubepack-slurm: resuming from " << result_file::kCheckpoint << "\"\n";
  // A pour goes on as a pour; a member's pour_from served only its start.
  s << "  resume_mode=-; [ \"$mode\" = --pour-only ] && resume_mode=--pour-only\n";
  s << "  if [ \"$resume_mode\" = - ]; then \"$cubepack\" run --resume . --threads \"$threads\" &\n";
  s << "  else \"$cubepack\" run --resume . --threads \"$threads\" --pour-only & fi\n";
  s << "elif [ \"$mode\" = - ]; then\n";
  s << "  \"$cubepack\" run " << result_file::kJob << " --out . --threads \"$threads\" &\n";
  s << "else\n";
  s << "  \"$cubepack\" run " << result_file::kJob << " --out . --threads \"$threads\" \"$mode\" &\n";
  s << "fi\n";
  s << "child=$!\n";
  // SIGTERM goes to cubepack too (Slurm signals every process of the job); the script waits for it to
  // checkpoint and records how it ended.
  s << "trap 'kill -TERM $child 2>/dev/null' TERM\n";
  s << "code=0\n";
  s << "while :; do wait $child; code=$?; kill -0 $child 2>/dev/null || break; done\n";
  s << "echo \"" << kAttemptExited << " $code\" >>" << kExitRecord << "\n";
  s << "exit $code\n";
  return s.str();
}

}  // namespace cubepack::cluster
