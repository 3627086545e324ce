#include "cubepack/cli/slurm_study.hpp"

#include <ostream>

#include "cubepack/cluster/slurm_client.hpp"
#include "cubepack/jobs/atomic_file.hpp"
#include "cubepack/jobs/exit_code.hpp"
#include "cubepack/jobs/job_config.hpp"
#include "cubepack/jobs/result_files.hpp"
#include "cubepack/jobs/study_plan.hpp"
#include "cubepack/jobs/study_runner.hpp"

namespace cubepack {

int submitStudyToSlurm(const StudyParse& study, const SlurmStudyOptions& options, std::ostream& out, std::ostream& err) {
  const auto folder = std::filesystem::absolute(options.out);
  const auto scripts = folder / "slurm";
  try {
    prepareStudyFolder(study, folder);
    std::filesystem::create_directories(scripts);
    const StudyPlan plan = planStudy(study, options.threads);
    std::vector<cluster::BatchTask> pours, members;
    for (const StudyPour& pour : plan.pours) {
      const auto dir = folder / "pours" / pour.name;
      std::filesystem::create_directories(dir);
      writeTextAtomically(dir / result_file::kJob, toJson(plan.jobs[pour.member]).dump(2) + "\n");
      pours.push_back({dir, true, std::nullopt});
    }
    for (const StudyMember& m : study.members) {
      const auto dir = folder / "members" / m.name;
      std::filesystem::create_directories(dir);
      writeTextAtomically(dir / result_file::kJob, toJson(plan.jobs[m.index]).dump(2) + "\n");
      const auto pour = folder / "pours" / plan.pours[plan.pour_of_member[m.index]].name / result_file::kLoose;
      members.push_back({dir, false, pour});
    }
    const std::string& name = study.config.name;
    const auto write = [&](const std::string& file, const std::string& text) {
      writeTextAtomically(scripts / file, text);
      return scripts / file;
    };
    cluster::SlurmClient slurm;
    const std::string pours_id =
        slurm.submit(write("pours.sh", cluster::batchScript(options.batch, name + "-pours", pours, options.threads, scripts)),
                     {cluster::arrayOption(pours.size(), options.parallel)});
    const std::string members_id = slurm.submit(
        write("members.sh", cluster::batchScript(options.batch, name + "-members", members, options.threads, scripts)),
        {cluster::arrayOption(members.size(), options.parallel), "--dependency=afterany:" + pours_id});
    const std::string collect_id =
        slurm.submit(write("collect.sh", cluster::collectScript(options.batch, name, folder, scripts)),
                     {"--dependency=afterany:" + members_id});
    out << "submitted study " << name << " to Slurm: pours array " << pours_id << " (" << pours.size()
        << " tasks), members array " << members_id << " (" << members.size() << " tasks";
    if (options.parallel > 0) out << ", " << options.parallel << " at once";
    out << "), tables job " << collect_id << "\n"
        << "follow it with squeue --me; each job's output is in its folder's slurm.log; the tables appear in "
        << folder.string() << "/ when job " << collect_id << " ends\n";
    return kExitOk;
  } catch (const cluster::SlurmError& e) {
    err << "error: " << e.what() << "\n";
    return kExitFailure;
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace cubepack
