#pragma once
// The stand-ins for a VLM that answer from the ground truth (the paper's "VLM GT"). A model sees
// only the composites, so the oracle answers what is under the masks it is shown, from the
// ground-truth masks of those views: the object filling most of them, or `wall` / `floor` when
// structure does. It never looks at the cluster's ground-truth instance, which a model cannot see
// (a cluster whose laser points are a jack's but whose masks show the pallet on it gets `pallet`).

#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "ctxmap/core/calibration.hpp"
#include "ctxmap/io/recording.hpp"

namespace ctxmap::reasoning {

// Per pixel (32FC1), the horizontal distance from the camera at which the pixel's ray meets the
// floor (base_link z = 0); +inf where the ray does not go down. It depends on the calibration only,
// so one image serves every frame.
cv::Mat floor_range_image(const core::Calibration& calibration);

// One view as the composite shows it, with the truth behind it.
struct ShownTruth {
  cv::Mat gt_ids;  // 16UC1: the frame's ground-truth instance ids, 0 = no object (walls, floor)
  cv::Mat shown;   // 8UC1, non-zero inside: the mask (or the piece of it) the composite marks
  // [m] horizontal distance from the camera to the nearest laser point of the view's observation.
  // A no-object pixel whose ray meets the floor nearer than this shows the floor in front of the
  // object; otherwise it shows a wall (the laser never hits the floor).
  double object_range = std::numeric_limits<double>::infinity();
};

// What fills the shown masks: an instance id > 0, kShownWall or kShownFloor.
inline constexpr int kShownWall = -1;
inline constexpr int kShownFloor = -2;

struct ShownContent {
  int label = kShownWall;
  double share = 0.0;  // mean over the views of the label's share of the shown pixels
  int views = 0;       // views that showed any pixel
};

// The plurality of the marked pixels, as a model looking at the composites would name it: wall,
// floor, or the object filling most of them. Each view's pixel shares are averaged over the
// views, so one close-up does not outvote the others, as a model weighs every view it is given.
// Ties go to the smaller label
// (floor, wall, then ids in order). Views of a size other than floor_range's, or showing no pixel,
// are skipped; none left: label kShownWall, share 0, views 0.
ShownContent shown_content(const std::vector<ShownTruth>& views, const cv::Mat& floor_range);

// The class and movability a model would name for the content: the object's ground-truth class
// and movability, or wall / floor (immovable). Unknown instance ids name nothing: class
// "unknown".
struct TruthAnswer {
  std::string object_class;
  core::Movability movability = core::Movability::kUnknown;
};
TruthAnswer truth_answer(const ShownContent& content, const io::GroundTruth& truth);

// The reply text of a model giving `answer`: the answer JSON, for the same parser real replies
// go through.
std::string reply_text(const TruthAnswer& answer, const std::string& explanation);

}  // namespace ctxmap::reasoning
