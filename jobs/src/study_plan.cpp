#include "cubepack/jobs/study_plan.hpp"

#include <algorithm>
#include <map>

#include "cubepack/jobs/packing_job_runner.hpp"
#include "cubepack/vibrated_packing.hpp"

namespace cubepack {

StudyPlan planStudy(const StudyParse& study, std::optional<int> threads) {
  StudyPlan plan;
  std::map<std::string, int> pour_of;
  for (const StudyMember& m : study.members) {
    JobConfig job = m.job;
    if (threads) job.simulation().threads = *threads;
    // The time step is part of the pour: resolved here as the job resolves it.
    const VibratedPacking probe(job.packing().job);
    nlohmann::json document = toJson(job);
    document["time_step"] = probe.job().simulation.time_step;
    const std::string key = pourDocument(document).dump();
    auto it = pour_of.find(key);
    if (it == pour_of.end()) {
      it = pour_of.emplace(key, static_cast<int>(plan.pours.size())).first;
      plan.pours.push_back({"", m.index});
    }
    plan.jobs.push_back(std::move(job));
    plan.pour_of_member.push_back(it->second);
  }
  std::map<int, int> pours_per_seed;
  for (const StudyPour& p : plan.pours) ++pours_per_seed[study.members[p.member].seed];
  const bool one_per_seed =
      std::all_of(pours_per_seed.begin(), pours_per_seed.end(), [](const auto& e) { return e.second == 1; });
  for (StudyPour& p : plan.pours) {
    const StudyMember& first = study.members[p.member];
    p.name = one_per_seed ? "seed=" + std::to_string(first.seed) : first.name;
  }
  return plan;
}

}  // namespace cubepack
