// The oracle's model of a model: what fills the marked pixels of the views shown, wall and floor
// told apart by where the pixel's ray meets the floor.
#include "ctxmap/reasoning/truth_answers.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "ctxmap/reasoning/answer_parser.hpp"

namespace ctxmap::reasoning {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

core::Calibration level_camera(double height) {
  core::Calibration c;
  c.camera = core::CameraModel::from_fov(64, 48, M_PI / 2);
  c.base_to_camera.z = height;
  return c;
}

TEST(FloorRange, RowsBelowTheHorizonMeetTheFloorAtHeightOverTheirSlope) {
  const core::Calibration c = level_camera(1.2);
  const cv::Mat range = floor_range_image(c);
  ASSERT_EQ(range.size(), cv::Size(64, 48));
  const double fy = c.camera.fy, cy = c.camera.cy;
  // A level camera: the ray of row v drops (v - cy) / fy per metre ahead; in the centre column the
  // floor is 1.2 * fy / (v - cy) ahead.
  for (int v : {30, 40, 47}) {
    const double expected = 1.2 * fy / (v - cy);
    // Column 31 lies off cx: the ray leans sideways by (31 - cx) / fx.
    const double sideways = std::hypot(1.0, (31 - c.camera.cx) / c.camera.fx);
    EXPECT_NEAR(range.at<float>(v, 31), expected * sideways, 1e-3 * expected) << v;
  }
  EXPECT_TRUE(std::isinf(range.at<float>(10, 31)));  // above the horizon
  EXPECT_TRUE(std::isinf(range.at<float>(23, 5)));   // row 23 lies above cy
}

struct Views {
  cv::Mat floor_range = cv::Mat(10, 10, CV_32FC1, cv::Scalar(kInf));
  std::vector<ShownTruth> views;
  ShownTruth& add() {
    views.push_back(
        {cv::Mat(10, 10, CV_16UC1, cv::Scalar(0)), cv::Mat(10, 10, CV_8UC1, cv::Scalar(0))});
    return views.back();
  }
};

TEST(ShownContent, EachViewWeighsTheSameWhateverItsMaskSize) {
  Views s;
  // View 1: 50 marked pixels, 30 of object 5 and 20 of wall. View 2: 10 pixels, all object 7.
  ShownTruth& a = s.add();
  a.shown(cv::Rect(0, 0, 10, 5)).setTo(255);
  a.gt_ids(cv::Rect(0, 0, 6, 5)).setTo(5);
  ShownTruth& b = s.add();
  b.shown(cv::Rect(0, 9, 10, 1)).setTo(255);
  b.gt_ids(cv::Rect(0, 9, 10, 1)).setTo(7);
  // Pixels summed, object 5 would win 30 to 10; per view, 7 has (0 + 1) / 2 against 5's 0.3.
  const ShownContent c = shown_content(s.views, s.floor_range);
  EXPECT_EQ(c.label, 7);
  EXPECT_DOUBLE_EQ(c.share, 0.5);
  EXPECT_EQ(c.views, 2);
}

TEST(ShownContent, NoObjectPixelsAreFloorWhereTheFloorShowsBeforeTheObject) {
  Views s;
  // Rows 5-9 meet the floor 2 m ahead, rows 0-4 never.
  s.floor_range(cv::Rect(0, 5, 10, 5)).setTo(2.0f);
  ShownTruth& v = s.add();
  v.shown.setTo(255);
  v.gt_ids(cv::Rect(0, 0, 10, 3)).setTo(4);  // 30 object pixels, 20 wall, 50 floor
  v.object_range = 3.0;
  ShownContent c = shown_content(s.views, s.floor_range);
  EXPECT_EQ(c.label, kShownFloor);
  EXPECT_DOUBLE_EQ(c.share, 0.5);
  // The object stands 1.5 m away: the floor 2 m ahead lies behind it, those pixels show the wall.
  s.views[0].object_range = 1.5;
  c = shown_content(s.views, s.floor_range);
  EXPECT_EQ(c.label, kShownWall);
  EXPECT_DOUBLE_EQ(c.share, 0.7);
}

TEST(ShownContent, TiesGoToTheSmallerLabelAndUnusableViewsAreSkipped) {
  Views s;
  ShownTruth& v = s.add();
  v.shown(cv::Rect(0, 0, 4, 1)).setTo(255);
  v.gt_ids(cv::Rect(0, 0, 2, 1)).setTo(9);
  v.gt_ids(cv::Rect(2, 0, 2, 1)).setTo(3);
  s.add();  // marks nothing
  s.views.push_back(
      {cv::Mat(5, 5, CV_16UC1, cv::Scalar(8)), cv::Mat(5, 5, CV_8UC1, cv::Scalar(255))});
  const ShownContent c = shown_content(s.views, s.floor_range);
  EXPECT_EQ(c.label, 3);
  EXPECT_EQ(c.views, 1);
  const ShownContent none = shown_content({}, s.floor_range);
  EXPECT_EQ(none.views, 0);
  EXPECT_EQ(none.label, kShownWall);
}

TEST(TruthAnswer, NamesTheObjectOrTheStructureAndParsesAsAModelsReply) {
  io::GroundTruth gt;
  io::GtObject jack;
  jack.id = 14;
  jack.class_name = "pallet jack";
  jack.movability = core::Movability::kMobile;
  gt.objects.push_back(jack);
  const Ontology ontology =
      load_ontology(std::string(CTXMAP_SOURCE_DIR) + "/prompts/ontology.yaml");
  const struct {
    int label;
    const char* cls;
    core::Movability movability;
    AnswerStatus status;
  } cases[] = {{14, "pallet jack", core::Movability::kMobile, AnswerStatus::kOk},
               {kShownWall, "wall", core::Movability::kImmovable, AnswerStatus::kOk},
               {kShownFloor, "floor", core::Movability::kImmovable, AnswerStatus::kOk},
               {99, "unknown", core::Movability::kUnknown, AnswerStatus::kUnknown}};
  for (const auto& k : cases) {
    const TruthAnswer a = truth_answer({k.label, 1.0, 1}, gt);
    EXPECT_EQ(a.object_class, k.cls);
    EXPECT_EQ(a.movability, k.movability);
    const ParsedAnswer p = parse_answer(reply_text(a, "seen"), ontology);
    EXPECT_EQ(p.status, k.status) << k.cls;
    if (k.status == AnswerStatus::kOk) {
      EXPECT_EQ(p.object_class, k.cls);
      EXPECT_EQ(p.movability, k.movability);
      EXPECT_EQ(p.explanation, "seen");
    }
  }
}

}  // namespace
}  // namespace ctxmap::reasoning
