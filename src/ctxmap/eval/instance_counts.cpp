#include "ctxmap/eval/instance_counts.hpp"

#include <map>
#include <set>

#include "ctxmap/core/error.hpp"

namespace ctxmap::eval {

InstanceCounts count_instances(const std::vector<fusion::SemanticPoint>& predicted,
                               const std::vector<GtPointLabel>& truth, double min_share) {
  if (predicted.size() != truth.size())
    throw core::Error("instance counts: " + std::to_string(predicted.size()) +
                      " predicted points but " + std::to_string(truth.size()) + " truth labels");
  std::map<int, long> points;                 // N_g
  std::map<int, std::map<int, long>> shares;  // g -> s -> n(g, s)
  std::set<int> predicted_ids;
  for (std::size_t i = 0; i < predicted.size(); ++i) {
    if (predicted[i].instance > 0) predicted_ids.insert(predicted[i].instance);
    if (truth[i].void_point || truth[i].instance <= 0) continue;
    ++points[truth[i].instance];
    if (predicted[i].instance > 0) ++shares[truth[i].instance][predicted[i].instance];
  }
  std::map<int, std::set<int>> parts;  // g -> its significant segments
  std::map<int, int> owners;           // s -> how many true instances it is a significant part of
  for (const auto& [g, by_segment] : shares)
    for (const auto& [s, n] : by_segment)
      if (static_cast<double>(n) >= min_share * static_cast<double>(points[g])) {
        parts[g].insert(s);
        ++owners[s];
      }
  InstanceCounts c;
  c.gt = static_cast<int>(points.size());
  c.predicted = static_cast<int>(predicted_ids.size());
  for (const auto& [g, segments] : parts) {
    if (segments.size() >= 2) c.split_ids.push_back(g);
    bool merged = false;
    for (const int s : segments) merged = merged || owners[s] >= 2;
    if (merged) c.merged_ids.push_back(g);
  }
  c.merged = static_cast<int>(c.merged_ids.size());
  c.split = static_cast<int>(c.split_ids.size());
  return c;
}

}  // namespace ctxmap::eval
