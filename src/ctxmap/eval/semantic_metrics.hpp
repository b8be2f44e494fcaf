#pragma once
// Scores of a contextual semantic map against ground truth on the map (gt_on_map.hpp), as defined
// in the paper (section VI-A): mIoU over the classes present in the ground truth, mAcc (balanced
// movability accuracy), and panoptic quality PQ with its factors SQ and RQ (Kirillov et al. 2019).
//
// Common rules:
// - Points whose truth is void are left out of every metric (COCO panoptic style).
// - Class names are compared after normalize_class; a predicted name counts as a ground-truth class
//   when it equals the class's name or one of the aliases of any object of that class. There is no
//   automatic singular/plural folding: "pallets" matches "pallet" only where an alias says so.
// - The predicted names "unlabeled", "unknown" and "" match no class.
// - A wrong predicted name that names another ground-truth class (directly, else via the first such
//   class's aliases in name order) is a false positive of that class; one that names no
//   ground-truth class is listed in predicted_classes_absent_from_gt and counted in no class (only
//   as the true class's miss).

#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "ctxmap/core/semantics.hpp"
#include "ctxmap/eval/gt_on_map.hpp"
#include "ctxmap/fusion/semantic_map.hpp"
#include "ctxmap/io/recording.hpp"

namespace ctxmap::eval {

// core::normalize_class: "  Pallet_Jack " and "pallet-jack" become "pallet jack".
std::string normalize_class(std::string_view name);

struct ClassRow {
  std::string name;  // normalised
  // Semantic segmentation, counted on points.
  double iou = 0.0;
  long tp = 0, fp = 0, fn = 0;
  // Panoptic quality, counted on segments.
  double pq = 0.0, sq = 0.0, rq = 0.0;
  long gt_points = 0;
  int gt_segments = 0;
  int pred_segments = 0;  // predicted segments of this class that were counted (matched or FP)
  int matched = 0;        // true-positive segment pairs
};

struct MovabilityRow {
  core::Movability movability = core::Movability::kUnknown;
  double accuracy = 0.0;
  long points = 0;  // valid ground-truth points of this movability
};

struct SemanticMetrics {
  // Fractions in [0, 1]; 0 when the ground truth holds no valid point.
  double miou = 0.0, macc = 0.0, pq = 0.0, sq = 0.0, rq = 0.0;
  std::vector<ClassRow> classes;          // the ground-truth classes present, by name
  std::vector<MovabilityRow> movability;  // immovable, movable, mobile: those present
  std::vector<std::string> predicted_classes_absent_from_gt;  // normalised, sorted
  int valid_points = 0, void_points = 0;
  // Predicted segments left out of PQ because more than half of their points lie on void.
  int void_segments_ignored = 0;
};

// predicted[i] and truth[i] describe the same map point; objects supply the aliases. Throws
// core::Error when the two point lists differ in length.
//
// mIoU: for a ground-truth class c, TP = points of c predicted as c, FN = points of c predicted
// otherwise, FP = points of another ground-truth class predicted as c.
// mAcc: per movability class present (immovable, movable, mobile; ground truth "unknown" is not a
// class and is left out), the share of its valid points predicted with that movability; averaged.
// PQ: ground-truth segments are the instances (their valid points); predicted segments are the
// predicted instances > 0, restricted to points with valid truth (COCO's subtraction of void from
// the union), with the majority of their points' class names as their class. As in COCO, a
// predicted segment with more than half of its points on void is not a false positive. A pair is a
// true positive when the classes match and IoU > 0.5 (0.5 itself is no match), which makes matches
// unique. Per class over the ground-truth classes present: PQ = sum IoU / (TP + FP/2 + FN/2),
// SQ = mean IoU of the TPs (0 without any), RQ = TP / (TP + FP/2 + FN/2); then averaged. Predicted
// segments whose class is absent from the ground truth are counted in no class.
SemanticMetrics evaluate_semantic_map(const std::vector<fusion::SemanticPoint>& predicted,
                                      const std::vector<GtPointLabel>& truth,
                                      const std::vector<io::GtObject>& objects);

// The truth drawn like a prediction (for figures and semantic_map_gt.csv): each point at the
// predicted point's position with its true class, instance and movability; void points unlabeled.
std::vector<fusion::SemanticPoint> truth_as_points(
    const std::vector<fusion::SemanticPoint>& predicted, const std::vector<GtPointLabel>& truth);

// Wrong objects: predicted instances whose class (after normalize_class, or one of the aliases of
// the true class) is not their points' majority true class; instances mostly on void are not
// judged.
std::set<int> wrong_instances(const std::vector<fusion::SemanticPoint>& predicted,
                              const std::vector<GtPointLabel>& truth,
                              const std::vector<io::GtObject>& objects);

nlohmann::json to_json(const SemanticMetrics& metrics);
// Summary table (percent, 2 decimals), then the per-class and the movability tables.
std::string to_markdown(const SemanticMetrics& metrics);

}  // namespace ctxmap::eval
