#include "ctxmap/fusion/oracle_fusion.hpp"

#include <map>
#include <unordered_map>

#include "ctxmap/core/error.hpp"

namespace ctxmap::fusion {

namespace {

// For each true instance, the predicted object holding most of its points (ties: the smaller id).
std::map<int, int> majority_objects(const std::vector<SemanticPoint>& points,
                                    const std::vector<PointTruth>& truth) {
  std::map<int, std::map<int, int>> votes;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!truth[i].void_point && points[i].instance > 0)
      ++votes[truth[i].instance][points[i].instance];
  std::map<int, int> out;
  for (const auto& [instance, counts] : votes) {
    int best = 0, count = 0;
    for (const auto& [object, n] : counts)
      if (n > count) best = object, count = n;
    out[instance] = best;
  }
  return out;
}

}  // namespace

std::vector<ObjectLabel> impose_true_instances(std::vector<SemanticPoint>& points,
                                               const std::vector<PointTruth>& truth,
                                               const std::vector<ObjectLabel>& objects,
                                               bool truth_attributes) {
  if (truth.size() != points.size())
    throw core::Error("oracle fusion: " + std::to_string(truth.size()) + " true labels for " +
                      std::to_string(points.size()) + " points");
  const std::map<int, int> holder = majority_objects(points, truth);
  std::unordered_map<int, const ObjectLabel*> object_of;
  for (const auto& o : objects) object_of[o.instance] = &o;
  for (std::size_t i = 0; i < points.size(); ++i) {
    SemanticPoint& p = points[i];
    const PointTruth& t = truth[i];
    if (t.void_point) {
      p = {p.p, kUnlabeled, 0, core::Movability::kUnknown};
      continue;
    }
    p.instance = t.instance;
    p.class_name = std::string(core::kUnknownClass);
    p.movability = core::Movability::kUnknown;
    if (truth_attributes) {
      p.class_name = t.class_name;
      p.movability = t.movability;
      continue;
    }
    const auto h = holder.find(t.instance);
    if (h == holder.end()) continue;
    p.class_name = object_of.at(h->second)->class_name;
    p.movability = object_of.at(h->second)->movability;
  }
  // Objects are the true instances now.
  std::map<int, ObjectLabel> by_instance;
  for (const auto& p : points) {
    if (p.instance <= 0) continue;
    auto& o = by_instance[p.instance];
    o.instance = p.instance;
    o.class_name = p.class_name;
    o.movability = p.movability;
  }
  std::vector<ObjectLabel> out;
  for (auto& [id, o] : by_instance) out.push_back(std::move(o));
  return out;
}

}  // namespace ctxmap::fusion
