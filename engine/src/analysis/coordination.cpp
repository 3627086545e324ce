#include "cubepack/analysis/coordination.hpp"

#include <algorithm>
#include <limits>
#include <utility>

#include "cubepack/analysis/container_frame.hpp"

namespace cubepack::analysis {

Coordination coordination(const Snapshot& snapshot, const SamplingRegion& region) {
  const int n = snapshot.bodyCount();
  Coordination result;
  result.per_body.assign(n, 0);
  result.wall_contacts.assign(n, 0);
  // Distinct body pairs and body-wall pairs: sorted and deduplicated, so the order of the records is irrelevant.
  std::vector<std::pair<int, int>> pairs, walls;
  for (const ContactRecord& c : snapshot.contacts) {
    if (c.body_j >= 0) {
      if (c.body_j != c.body_i) pairs.emplace_back(std::min(c.body_i, c.body_j), std::max(c.body_i, c.body_j));
    } else {
      walls.emplace_back(c.body_i, -1 - c.body_j);
    }
  }
  for (auto* list : {&pairs, &walls}) {
    std::sort(list->begin(), list->end());
    list->erase(std::unique(list->begin(), list->end()), list->end());
  }
  for (const auto& [i, j] : pairs) {
    ++result.per_body.at(i);
    ++result.per_body.at(j);
  }
  for (const auto& [i, w] : walls) ++result.wall_contacts.at(i);
  result.touching_pairs = static_cast<long>(pairs.size());

  const ContainerFrame frame = containerFrame(snapshot);
  long sum = 0, sum_region = 0;
  int max_cn = 0;
  for (int b = 0; b < n; ++b) {
    const int k = result.per_body[b];
    sum += k;
    max_cn = std::max(max_cn, k);
    result.bodies_touching_walls += result.wall_contacts[b] > 0;
    if (region.contains(frame.wrap(snapshot.position[b]))) {
      ++result.bodies_in_region;
      sum_region += k;
    }
  }
  result.histogram.assign(n > 0 ? max_cn + 1 : 0, 0);
  for (int b = 0; b < n; ++b) ++result.histogram[result.per_body[b]];
  result.mean = n > 0 ? static_cast<double>(sum) / n : 0;
  result.mean_in_region = result.bodies_in_region > 0 ? static_cast<double>(sum_region) / result.bodies_in_region
                                                    : std::numeric_limits<double>::quiet_NaN();
  return result;
}

}  // namespace cubepack::analysis
