#include "ctxmap/association/cluster_metrics.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <unordered_map>

#include "ctxmap/core/error.hpp"

namespace ctxmap::association {

ClusterMetrics cluster_metrics(const std::vector<Cluster>& clusters,
                               const std::vector<Observation>& observations) {
  ClusterMetrics m;
  m.clusters = static_cast<int>(clusters.size());

  std::unordered_map<int, const Observation*> by_id;
  std::map<int, int> observations_of;  // true instance -> observation count
  for (const auto& o : observations) {
    by_id[o.id] = &o;
    if (o.gt_instance > 0) ++observations_of[o.gt_instance];
  }
  m.true_instances = static_cast<int>(observations_of.size());

  std::size_t majority_points = 0, labelled_points = 0;
  std::map<int, int> best_in_one_cluster;  // true instance -> most observations in one cluster
  std::map<int, bool> recovered;           // true instance -> majority of some cluster
  std::map<int, int> dominated_cluster;    // true instance -> clusters it is the majority of
  std::map<int, int> clusters_holding;     // true instance -> clusters holding any of it
  std::map<int, std::set<int>> clustered_frames;  // true instance -> frames of its clustered obs
  for (const auto& c : clusters) {
    std::map<int, std::size_t> points_of;  // ordered, so ties go to the smaller instance
    std::map<int, int> count_of;
    for (int id : c.observations) {
      const auto it = by_id.find(id);
      if (it == by_id.end())
        throw core::Error("cluster " + std::to_string(c.id) + " names unknown observation " +
                          std::to_string(id));
      const Observation& o = *it->second;
      if (o.gt_instance < 0) continue;
      points_of[o.gt_instance] += o.points.size();
      ++count_of[o.gt_instance];
      if (o.gt_instance > 0) clustered_frames[o.gt_instance].insert(o.frame);
    }
    int majority = -1;
    std::size_t best = 0, total = 0;
    for (const auto& [instance, points] : points_of) {
      total += points;
      if (points > best) {
        best = points;
        majority = instance;
      }
    }
    majority_points += best;
    labelled_points += total;
    if (majority > 0) {
      recovered[majority] = true;
      ++dominated_cluster[majority];
    }
    for (const auto& [instance, count] : count_of) {
      if (instance <= 0) continue;
      best_in_one_cluster[instance] = std::max(best_in_one_cluster[instance], count);
      ++clusters_holding[instance];
    }
  }
  if (labelled_points > 0)
    m.purity = static_cast<double>(majority_points) / static_cast<double>(labelled_points);

  double completeness_sum = 0;
  for (const auto& [instance, count] : observations_of) {
    const int best = best_in_one_cluster[instance];
    completeness_sum += static_cast<double>(best) / count;
    if (recovered[instance]) ++m.instances_recovered;
    if (clustered_frames[instance].size() >= 2) {
      ++m.instances_seen_twice;
      if (clusters_holding[instance] == 1 && dominated_cluster[instance] >= 1)
        ++m.instances_exactly_one_cluster;
    }
  }
  if (m.true_instances > 0) m.completeness = completeness_sum / m.true_instances;
  return m;
}

}  // namespace ctxmap::association
