#pragma once
// The paper's "fusion GT": the semantic map with every GM point's instance taken from the ground
// truth, so the fusion row measures the attributes the reasoning stage predicted, not the
// clustering.

#include <string>
#include <vector>

#include "ctxmap/core/semantics.hpp"
#include "ctxmap/fusion/semantic_map.hpp"

namespace ctxmap::fusion {

// The ground truth of one GM point (the pipeline fills it from eval::ground_truth_labels; fusion
// does not depend on eval).
struct PointTruth {
  bool void_point = true;  // belongs to no object
  int instance = 0;
  std::string class_name;
  core::Movability movability = core::Movability::kUnknown;
};

// truth[i] is the truth of points[i]. Void points become unlabeled; every other point takes its
// true instance, with the class and movability of the predicted object (in `objects`) holding most
// of that instance's points (unknown when none does), or with `truth_attributes` its true class
// and movability. Returns the objects the map then holds: one per true instance with points, by
// instance, with those attributes. Throws core::Error on a size mismatch.
std::vector<ObjectLabel> impose_true_instances(std::vector<SemanticPoint>& points,
                                               const std::vector<PointTruth>& truth,
                                               const std::vector<ObjectLabel>& objects,
                                               bool truth_attributes);

}  // namespace ctxmap::fusion
