#include "ctxmap/perception/amg.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstddef>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <utility>
#include <vector>

#include "ctxmap/core/error.hpp"

namespace ctxmap::perception {
namespace {

// Lattice points within a disc around an integer centre (Gauss's circle problem), the areas of the
// fake model's masks below: d^2 <= 9 -> 29, d^2 <= 25 -> 81, d^2 <= 49 -> 149.
constexpr int kArea3 = 29;
constexpr int kArea5 = 81;
constexpr int kArea7 = 149;

// An object of the fake model's scene.
struct Object {
  core::Vec2 centre;    // image pixels
  bool hole = false;    // mask 0 gets a 5-pixel hole (a plus) at the centre
  bool island = false;  // mask 2 gets a 5-pixel island (a plus) 11 px right of the centre
};

struct FakeEmbedding : PromptableModel::Embedding {
  core::Vec2 origin;  // where the encoded image lies in the full image
};

// A promptable model in closed form. For a point prompt p (encoded-image pixels) mask k is a disc
// of squared radius r2[k] around p, or, when the scene has objects, around the object nearest to
// p; its logits are (r2[k] - d^2) / g[k], d the distance of a pixel (x, y) (integer indices) from
// the centre, so g sets the stability score. Its predicted IoU is a[k] - b * (p's image y) + c *
// (the encoded image's width). With a box, the single mask is the box (logit 10 inside, -10
// outside, IoU 0.9); without, the single mask is mask 1. Test images carry their own coordinates
// (blue = x, green = y), so the model knows where a crop lies in the image.
class FakeModel final : public PromptableModel {
 public:
  std::array<double, 3> r2{9.5, 25.5, 49.5};  // radii 3, 5, 7 on the pixel lattice
  std::array<double, 3> g{0.25, 0.25, 0.25};  // sharp: stability exactly 1 at integer centres
  std::array<double, 3> a{0.90, 0.91, 0.92};
  double b = 0.0;
  double c = 0.0;
  std::vector<Object> objects;
  bool wrong_size = false;  // answer with logits one row short

  mutable std::vector<cv::Size> encoded;
  mutable std::vector<std::pair<std::size_t, bool>> calls;  // prompts, multimask
  mutable std::vector<Prompt> prompts_seen;

  std::unique_ptr<Embedding> encode(const cv::Mat& bgr) const override {
    auto e = std::make_unique<FakeEmbedding>();
    e->image_size = bgr.size();
    const cv::Vec3b corner = bgr.at<cv::Vec3b>(0, 0);
    e->origin = core::Vec2(corner[0], corner[1]);
    encoded.push_back(bgr.size());
    return e;
  }

  std::vector<PromptMasks> decode(const Embedding& embedding, const std::vector<Prompt>& prompts,
                                  bool multimask) const override {
    const auto& e = dynamic_cast<const FakeEmbedding&>(embedding);
    calls.emplace_back(prompts.size(), multimask);
    std::vector<PromptMasks> out;
    for (const Prompt& p : prompts) {
      prompts_seen.push_back(p);
      PromptMasks pm;
      if (p.box) {
        cv::Mat logits(e.image_size, CV_32FC1, cv::Scalar(-10.0f));
        logits(cv::Rect(*p.box)).setTo(10.0f);
        pm.logits.push_back(logits);
        pm.iou_predictions.push_back(0.9f);
        out.push_back(std::move(pm));
        continue;
      }
      const core::Vec2 in_image = p.points.at(0) + e.origin;
      core::Vec2 centre = p.points[0];
      const Object* object = nullptr;
      for (const Object& o : objects)
        if (!object || (o.centre - in_image).norm() < (object->centre - in_image).norm())
          object = &o;
      if (object) centre = object->centre - e.origin;
      const std::vector<int> ks = multimask ? std::vector<int>{0, 1, 2} : std::vector<int>{1};
      for (const int k : ks) {
        pm.logits.push_back(disc(e.image_size, centre, k, object));
        pm.iou_predictions.push_back(
            static_cast<float>(a[k] - b * in_image.y() + c * e.image_size.width));
      }
      out.push_back(std::move(pm));
    }
    return out;
  }

 private:
  cv::Mat disc(cv::Size size, const core::Vec2& centre, int k, const Object* object) const {
    cv::Mat logits(wrong_size ? cv::Size(size.width, size.height - 1) : size, CV_32FC1);
    for (int y = 0; y < logits.rows; ++y)
      for (int x = 0; x < logits.cols; ++x) {
        const double d2 = (x - centre.x()) * (x - centre.x()) + (y - centre.y()) * (y - centre.y());
        logits.at<float>(y, x) = static_cast<float>((r2[k] - d2) / g[k]);
      }
    const auto plus = [&](double cx, double cy, float value) {
      const cv::Point c0(static_cast<int>(cx), static_cast<int>(cy));
      for (const cv::Point d :
           {cv::Point(0, 0), cv::Point(1, 0), cv::Point(-1, 0), cv::Point(0, 1), cv::Point(0, -1)})
        logits.at<float>(c0 + d) = value;
    };
    if (object && object->hole && k == 0) plus(centre.x(), centre.y(), -5.0f);
    if (object && object->island && k == 2) plus(centre.x() + 11, centre.y(), 5.0f);
    return logits;
  }
};

// An image that carries its coordinates: blue = x, green = y.
cv::Mat coordinate_image(int width, int height) {
  cv::Mat bgr(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(x), static_cast<uchar>(y), 0);
  return bgr;
}

// The filters off, so a test turns on only the one it is about.
AmgConfig open_config(int points_per_side) {
  AmgConfig c;
  c.points_per_side = points_per_side;
  c.pred_iou_thresh = 0.0;
  c.stability_score_thresh = 0.0;
  return c;
}

// The centre of a mask's box, in image pixels.
core::Vec2 box_centre(const Mask& m) {
  return {m.box.x + (m.box.width - 1) / 2.0, m.box.y + (m.box.height - 1) / 2.0};
}

// What every returned mask must hold whatever the config: a full-size 0 / 255 bitmap whose tight
// box and area the mask states.
void expect_well_formed(const std::vector<Mask>& masks, cv::Size image) {
  for (const Mask& m : masks) {
    ASSERT_EQ(m.bitmap.type(), CV_8UC1);
    ASSERT_EQ(m.bitmap.size(), image);
    EXPECT_EQ(cv::countNonZero(m.bitmap == 0) + cv::countNonZero(m.bitmap == 255), image.area());
    EXPECT_EQ(m.box, cv::boundingRect(m.bitmap));
    EXPECT_EQ(m.area, cv::countNonZero(m.bitmap));
    EXPECT_GE(m.score, 0.0);
    EXPECT_LE(m.score, 1.0);
    EXPECT_EQ(m.gt_instance, -1);
  }
}

// The counters only ever fall along the chain of filters.
void expect_chain(const AmgStats& s) {
  EXPECT_LE(s.after_iou, s.masks_decoded);
  EXPECT_LE(s.after_stability, s.after_iou);
  EXPECT_LE(s.after_crop_edge, s.after_stability);
  EXPECT_LE(s.after_nms, s.after_crop_edge);
  EXPECT_LE(s.masks, s.after_nms);
}

// --- Building blocks ---

TEST(Amg, PointGridIsCellCentresRowMajorXFastest) {
  const std::vector<core::Vec2> g2 = point_grid(2);
  ASSERT_EQ(g2.size(), 4u);
  EXPECT_EQ(g2[0], core::Vec2(0.25, 0.25));
  EXPECT_EQ(g2[1], core::Vec2(0.75, 0.25));
  EXPECT_EQ(g2[2], core::Vec2(0.25, 0.75));
  EXPECT_EQ(g2[3], core::Vec2(0.75, 0.75));

  const std::vector<core::Vec2> g32 = point_grid(32);
  ASSERT_EQ(g32.size(), 1024u);
  EXPECT_DOUBLE_EQ(g32[0].x(), 1.0 / 64);
  EXPECT_DOUBLE_EQ(g32[0].y(), 1.0 / 64);
  EXPECT_DOUBLE_EQ(g32[1].x(), 3.0 / 64);  // x runs fastest
  EXPECT_DOUBLE_EQ(g32[1].y(), 1.0 / 64);
  EXPECT_DOUBLE_EQ(g32[32].x(), 1.0 / 64);
  EXPECT_DOUBLE_EQ(g32[32].y(), 3.0 / 64);
  EXPECT_EQ(g32[1023], core::Vec2(63.0 / 64, 63.0 / 64));

  EXPECT_EQ(point_grid(1), std::vector<core::Vec2>{core::Vec2(0.5, 0.5)});
  EXPECT_TRUE(point_grid(0).empty());
}

TEST(Amg, CropBoxesOf640x480WithOneLayer) {
  // Layer 1: 2 crops per side; overlap = int(512/1500 * 480 * 2/2) = int(163.84) = 163;
  // crop_w = ceil((163 + 640) / 2) = 402, crop_h = ceil((163 + 480) / 2) = 322;
  // x0 in {0, 402 - 163 = 239}, y0 in {0, 322 - 163 = 159}, x0 outer; the far crops are clipped
  // to the image: x1 = min(239 + 402, 640) = 640, y1 = min(159 + 322, 480) = 480.
  const std::vector<CropBox> boxes = crop_boxes({640, 480}, 1, 512.0 / 1500.0);
  ASSERT_EQ(boxes.size(), 5u);
  EXPECT_EQ(boxes[0].box, cv::Rect(0, 0, 640, 480));
  EXPECT_EQ(boxes[1].box, cv::Rect(0, 0, 402, 322));
  EXPECT_EQ(boxes[2].box, cv::Rect(0, 159, 402, 321));
  EXPECT_EQ(boxes[3].box, cv::Rect(239, 0, 401, 322));
  EXPECT_EQ(boxes[4].box, cv::Rect(239, 159, 401, 321));
  EXPECT_EQ(boxes[0].layer, 0);
  for (std::size_t i = 1; i < boxes.size(); ++i) EXPECT_EQ(boxes[i].layer, 1);

  // Layer 2 adds 4 x 4 crops.
  const std::vector<CropBox> two = crop_boxes({640, 480}, 2, 512.0 / 1500.0);
  ASSERT_EQ(two.size(), 21u);
  EXPECT_EQ(two[5].layer, 2);
  EXPECT_EQ(two[20].layer, 2);
  EXPECT_EQ(crop_boxes({640, 480}, 0, 0.3).size(), 1u);
  EXPECT_THROW(crop_boxes({0, 480}, 0, 0.3), core::Error);
}

TEST(Amg, StabilityScoreCountsAboveBothOffsets) {
  const cv::Mat logits = (cv::Mat_<float>(2, 3) << -2.0f, -0.5f, 0.5f, 1.5f, 3.0f, -1.0f);
  // Above 0 + 1: {1.5, 3}; above 0 - 1: {-0.5, 0.5, 1.5, 3} (-1 is not above -1).
  EXPECT_DOUBLE_EQ(stability_score(logits, 0.0, 1.0), 0.5);
  // Above 0.5 on both sides: {1.5, 3} (0.5 is not above 0.5).
  EXPECT_DOUBLE_EQ(stability_score(logits, 0.5, 0.0), 1.0);
  // Above 2 + 1: none; above 2 - 1: {1.5, 3}.
  EXPECT_DOUBLE_EQ(stability_score(logits, 2.0, 1.0), 0.0);
  // Nothing above either threshold: 0, not NaN.
  EXPECT_DOUBLE_EQ(stability_score(cv::Mat(3, 3, CV_32FC1, cv::Scalar(-5.0f)), 0.0, 1.0), 0.0);
}

TEST(Amg, MaskBoxIsInclusive) {
  cv::Mat m = cv::Mat::zeros(8, 10, CV_8UC1);
  EXPECT_EQ(mask_box_xyxy(m), cv::Vec4i(0, 0, 0, 0));
  m.at<uchar>(3, 2) = 255;  // (x 2, y 3)
  m.at<uchar>(5, 6) = 255;  // (x 6, y 5)
  EXPECT_EQ(mask_box_xyxy(m), cv::Vec4i(2, 3, 6, 5));
  m.at<uchar>(7, 9) = 1;  // any non-zero value is inside
  EXPECT_EQ(mask_box_xyxy(m), cv::Vec4i(2, 3, 9, 7));
}

TEST(Amg, BoxIouUsesTorchvisionAreas) {
  // Areas 100 and 100, intersection 5 x 5 = 25: 25 / 175.
  EXPECT_DOUBLE_EQ(box_iou_xyxy({0, 0, 10, 10}, {5, 5, 15, 15}), 25.0 / 175.0);
  EXPECT_DOUBLE_EQ(box_iou_xyxy({0, 0, 10, 10}, {0, 0, 10, 10}), 1.0);
  // Sharing the column x = 10 is no overlap in this convention.
  EXPECT_DOUBLE_EQ(box_iou_xyxy({0, 0, 10, 10}, {10, 0, 20, 10}), 0.0);
  // Box [0, 0, 10, 5] inside [0, 0, 10, 10]: 50 / 100.
  EXPECT_DOUBLE_EQ(box_iou_xyxy({0, 0, 10, 10}, {0, 0, 10, 5}), 0.5);
  // Two zero-area boxes: no union, IoU 0.
  EXPECT_DOUBLE_EQ(box_iou_xyxy({3, 3, 3, 3}, {3, 3, 3, 3}), 0.0);
}

TEST(Amg, BoxNmsKeepsByScoreThenIndex) {
  const std::vector<cv::Vec4i> boxes{
      {0, 0, 10, 10},    // 0: IoU 81/119 = 0.68 with 1, 90/100 = 0.9 with 4
      {1, 1, 11, 11},    // 1: the best score
      {0, 0, 10, 10},    // 2: a copy of 0 with the same score
      {20, 20, 30, 30},  // 3: apart from the rest
      {0, 0, 10, 9},     // 4: IoU 72/118 = 0.61 with 1
  };
  const std::vector<double> scores{0.5, 0.9, 0.5, 0.5, 0.8};
  // 1 kept; 4 kept (0.61 <= 0.7); 0 dropped by 4 (0.9); 2 likewise; 3 kept.
  EXPECT_EQ(box_nms(boxes, scores, 0.7), (std::vector<int>{1, 4, 3}));
  // Equal scores: the lower index wins.
  EXPECT_EQ(box_nms({{0, 0, 10, 10}, {0, 0, 10, 10}, {50, 50, 60, 60}}, {0.5, 0.5, 0.5}, 0.7),
            (std::vector<int>{0, 2}));
  EXPECT_EQ(box_nms({{0, 0, 10, 10}, {0, 0, 10, 10}}, {0.4, 0.5}, 0.7), (std::vector<int>{1}));
  // Dropped only above the threshold: an IoU of exactly 0.5 survives 0.5.
  EXPECT_EQ(box_nms({{0, 0, 10, 10}, {0, 0, 10, 5}}, {0.9, 0.8}, 0.5), (std::vector<int>{0, 1}));
  EXPECT_EQ(box_nms({{0, 0, 10, 10}, {0, 0, 10, 5}}, {0.9, 0.8}, 0.49), (std::vector<int>{0}));
  EXPECT_TRUE(box_nms({}, {}, 0.7).empty());
  EXPECT_THROW(box_nms({{0, 0, 1, 1}}, {}, 0.7), core::Error);
}

TEST(Amg, BoxNearCropEdge) {
  const cv::Size image(640, 480);
  const cv::Rect crop(239, 0, 401, 322);  // x0, y0, x1, y1 = 239, 0, 640, 322
  // x0 6 px right of the crop's inner left edge.
  EXPECT_TRUE(box_near_crop_edge({245, 50, 300, 100}, crop, image));
  // Near the crop's top and right edges, but those are the image's edges.
  EXPECT_FALSE(box_near_crop_edge({300, 5, 630, 100}, crop, image));
  EXPECT_FALSE(box_near_crop_edge({300, 100, 400, 200}, crop, image));
  // The inclusive y1 of the box against the exclusive y1 = 322 of the crop, atol 20 inclusive.
  EXPECT_TRUE(box_near_crop_edge({300, 100, 400, 302}, crop, image));
  EXPECT_FALSE(box_near_crop_edge({300, 100, 400, 301}, crop, image));
  // Each coordinate is compared with its own: x1 near the crop's x0 is not near an edge.
  EXPECT_FALSE(box_near_crop_edge({100, 100, 245, 200}, crop, image));
  // The whole-image crop has no inner edge.
  EXPECT_FALSE(box_near_crop_edge({0, 0, 639, 479}, cv::Rect(0, 0, 640, 480), image));
}

// A 5-pixel plus centred at (x, y).
void draw_plus(cv::Mat& m, int x, int y, uchar value) {
  for (const cv::Point d :
       {cv::Point(0, 0), cv::Point(1, 0), cv::Point(-1, 0), cv::Point(0, 1), cv::Point(0, -1)})
    m.at<uchar>(cv::Point(x, y) + d) = value;
}

TEST(Amg, RemoveSmallRegionsFillsHoles) {
  cv::Mat square = cv::Mat::zeros(20, 20, CV_8UC1);
  square(cv::Rect(2, 2, 16, 16)).setTo(255);  // 256 px
  draw_plus(square, 10, 10, 0);               // a 5-pixel hole

  cv::Mat m = square.clone();
  EXPECT_FALSE(remove_small_regions(m, 5, true));  // 5 is not below 5
  EXPECT_EQ(cv::countNonZero(m), 251);
  EXPECT_TRUE(remove_small_regions(m, 10, true));
  EXPECT_EQ(cv::countNonZero(m), 256);
  EXPECT_EQ(cv::countNonZero(m == 255), 256);
  // Islands mode leaves holes alone.
  m = square.clone();
  EXPECT_FALSE(remove_small_regions(m, 10, false));
  EXPECT_EQ(cv::countNonZero(m), 251);
  // The reference counts every small component of the inverse as a hole, the 144-pixel frame
  // around the square that touches the image border too.
  m = square.clone();
  EXPECT_TRUE(remove_small_regions(m, 200, true));
  EXPECT_EQ(cv::countNonZero(m), 400);
}

TEST(Amg, RemoveSmallRegionsRemovesIslands) {
  cv::Mat base = cv::Mat::zeros(30, 30, CV_8UC1);
  base(cv::Rect(2, 2, 12, 12)).setTo(255);  // 144 px
  cv::Mat m = base.clone();
  draw_plus(m, 24, 24, 255);  // a 5-pixel island
  EXPECT_FALSE(remove_small_regions(m, 5, false));
  EXPECT_EQ(cv::countNonZero(m), 149);
  EXPECT_TRUE(remove_small_regions(m, 10, false));
  EXPECT_EQ(cv::countNonZero(m), 144);
  EXPECT_EQ(cv::countNonZero(m != base), 0);

  // Diagonal neighbours are one island (8-connectivity): 3 pixels, not three of 1.
  m = base.clone();
  for (int i = 0; i < 3; ++i) m.at<uchar>(20 + i, 20 + i) = 255;
  EXPECT_FALSE(remove_small_regions(m, 3, false));
  EXPECT_EQ(cv::countNonZero(m), 147);

  // Every island small: the largest stays.
  m = cv::Mat::zeros(30, 30, CV_8UC1);
  m(cv::Rect(2, 2, 3, 1)).setTo(255);  // 3 px
  draw_plus(m, 20, 20, 255);           // 5 px
  EXPECT_TRUE(remove_small_regions(m, 10, false));
  EXPECT_EQ(cv::countNonZero(m), 5);
  EXPECT_EQ(m.at<uchar>(20, 20), 255);
  // The only island, small, is kept as it is yet reported changed, as the reference does.
  EXPECT_TRUE(remove_small_regions(m, 10, false));
  EXPECT_EQ(cv::countNonZero(m), 5);
  // An empty mask has nothing to remove.
  m = cv::Mat::zeros(30, 30, CV_8UC1);
  EXPECT_FALSE(remove_small_regions(m, 10, false));
  EXPECT_FALSE(remove_small_regions(m, 10, true));
}

// --- Generation ---

TEST(Amg, GenerateDecodesTheGridInBatches) {
  FakeModel model;
  AmgConfig config = open_config(4);
  config.points_per_batch = 5;
  const cv::Mat image = coordinate_image(64, 64);
  AmgStats stats;
  const std::vector<Mask> masks = generate_masks(model, image, config, &stats);

  ASSERT_EQ(model.encoded, std::vector<cv::Size>{cv::Size(64, 64)});
  using Call = std::pair<std::size_t, bool>;
  EXPECT_EQ(model.calls, (std::vector<Call>{{5, true}, {5, true}, {5, true}, {1, true}}));
  // The grid at 64 px: 8, 24, 40, 56 in x and y, x fastest; one foreground point per prompt.
  ASSERT_EQ(model.prompts_seen.size(), 16u);
  EXPECT_EQ(model.prompts_seen[0].points, std::vector<core::Vec2>{core::Vec2(8, 8)});
  EXPECT_EQ(model.prompts_seen[1].points, std::vector<core::Vec2>{core::Vec2(24, 8)});
  EXPECT_EQ(model.prompts_seen[4].points, std::vector<core::Vec2>{core::Vec2(8, 24)});
  EXPECT_EQ(model.prompts_seen[15].points, std::vector<core::Vec2>{core::Vec2(56, 56)});
  for (const Prompt& p : model.prompts_seen) {
    EXPECT_EQ(p.labels, std::vector<int>{1});
    EXPECT_FALSE(p.box.has_value());
  }
  EXPECT_EQ(stats.encodes, 1);
  EXPECT_EQ(stats.decodes, 16);
  EXPECT_EQ(stats.masks_decoded, 48);
  // Discs of radius 3, 5, 7 around points 16 px apart: no two boxes overlap by IoU > 0.7 (the
  // concentric ones reach 100 / 196), so all 48 come back.
  EXPECT_EQ(stats.after_crop_edge, 48);
  EXPECT_EQ(stats.after_nms, 48);
  EXPECT_EQ(stats.masks, 48);
  ASSERT_EQ(masks.size(), 48u);
  expect_well_formed(masks, image.size());
  expect_chain(stats);
  // NMS order: by predicted IoU, mask 2 of every prompt (0.92) first, in prompt order.
  EXPECT_EQ(masks[0].box, cv::Rect(1, 1, 15, 15));
  EXPECT_EQ(masks[0].area, kArea7);
  EXPECT_FLOAT_EQ(static_cast<float>(masks[0].score), 0.92f);
  EXPECT_EQ(masks[1].box, cv::Rect(17, 1, 15, 15));
  EXPECT_EQ(masks[16].area, kArea5);
  EXPECT_EQ(masks[47].box, cv::Rect(53, 53, 7, 7));
  EXPECT_EQ(masks[47].area, kArea3);
}

TEST(Amg, PredIouThreshDropsTheLowerRows) {
  FakeModel model;
  model.a = {0.95, 0.96, 0.97};
  model.b = 0.002;  // IoU falls by 0.002 per px of the prompt's y
  AmgConfig config = open_config(4);
  config.pred_iou_thresh = 0.895;
  AmgStats stats;
  const std::vector<Mask> masks = generate_masks(model, coordinate_image(64, 64), config, &stats);
  // Rows y = 8, 24: IoU 0.934 .. 0.954 and 0.902 .. 0.922 pass; rows y = 40, 56: at most
  // 0.97 - 0.08 = 0.89 and 0.858, dropped.
  EXPECT_EQ(stats.masks_decoded, 48);
  EXPECT_EQ(stats.after_iou, 24);
  EXPECT_EQ(stats.after_stability, 24);
  ASSERT_EQ(masks.size(), 24u);
  for (const Mask& m : masks) {
    const double y = box_centre(m).y();
    EXPECT_TRUE(y == 8.0 || y == 24.0) << y;
  }
  // The best is mask 2 of the top row, and the score is the predicted IoU.
  EXPECT_FLOAT_EQ(static_cast<float>(masks[0].score), 0.954f);

  // Strictly above, in float32 as the reference compares: mask 1's 0.91f is not above 0.91
  // rounded to float32 (in double it would be: 0.91f = 0.9100000262).
  FakeModel flat;
  config.pred_iou_thresh = 0.91;
  generate_masks(flat, coordinate_image(64, 64), config, &stats);
  EXPECT_EQ(stats.after_iou, 16);
}

TEST(Amg, StabilityThreshDropsTheSoftMask) {
  FakeModel model;
  // Mask 1 soft: (25.5 - d^2) / 20 > 1 holds for d^2 <= 5 (21 px) of the 145 with d^2 <= 45.
  model.g = {0.25, 20.0, 0.25};
  AmgConfig config = open_config(4);
  config.stability_score_thresh = 0.9;
  AmgStats stats;
  const std::vector<Mask> masks = generate_masks(model, coordinate_image(64, 64), config, &stats);
  EXPECT_EQ(stats.after_iou, 48);
  EXPECT_EQ(stats.after_stability, 32);
  ASSERT_EQ(masks.size(), 32u);
  int n3 = 0;
  int n7 = 0;
  for (const Mask& m : masks) {
    EXPECT_NE(m.area, kArea5);
    n3 += m.area == kArea3;
    n7 += m.area == kArea7;
  }
  EXPECT_EQ(n3, 16);
  EXPECT_EQ(n7, 16);
  // At least the threshold passes: the sharp masks' stability is exactly 1.
  config.stability_score_thresh = 1.0;
  generate_masks(model, coordinate_image(64, 64), config, &stats);
  EXPECT_EQ(stats.after_stability, 32);
}

TEST(Amg, NmsMergesTheSameObjectFromNeighbouringPrompts) {
  FakeModel model;
  model.objects = {{{16, 16}}, {{48, 16}}, {{16, 48}}, {{48, 48}}};
  AmgConfig config = open_config(4);
  AmgStats stats;
  const cv::Mat image = coordinate_image(64, 64);
  const std::vector<Mask> masks = generate_masks(model, image, config, &stats);
  // Each quadrant's 4 prompts find its object: 4 identical copies of each of its 3 masks.
  EXPECT_EQ(stats.after_crop_edge, 48);
  EXPECT_EQ(stats.after_nms, 12);
  ASSERT_EQ(masks.size(), 12u);
  expect_well_formed(masks, image.size());
  // By IoU (mask 2, 1, 0), then by the first prompt to find the object: prompts 0, 2, 8, 10.
  const std::array<cv::Point, 4> centres{cv::Point(16, 16), cv::Point(48, 16), cv::Point(16, 48),
                                         cv::Point(48, 48)};
  const std::array<int, 3> radius{7, 5, 3};
  const std::array<int, 3> area{kArea7, kArea5, kArea3};
  for (std::size_t r = 0; r < 3; ++r)
    for (std::size_t o = 0; o < 4; ++o) {
      const Mask& m = masks[r * 4 + o];
      const int rad = radius[r];
      EXPECT_EQ(m.box, cv::Rect(centres[o].x - rad, centres[o].y - rad, 2 * rad + 1, 2 * rad + 1))
          << r << " " << o;
      EXPECT_EQ(m.area, area[r]);
    }
}

TEST(Amg, CropLayerDropsMasksAtInnerCropEdges) {
  FakeModel model;
  AmgConfig config = open_config(2);
  config.crop_n_layers = 1;
  AmgStats stats;
  const cv::Mat image = coordinate_image(64, 64);
  const std::vector<Mask> masks = generate_masks(model, image, config, &stats);
  // 64 x 64, layer 1: overlap = int(512/1500 * 64) = 21, crop side ceil((21 + 64) / 2) = 43,
  // origins 0 and 22: crops (0, 0, 43, 43), (0, 22, 43, 42), (22, 0, 42, 43), (22, 22, 42, 42).
  EXPECT_EQ(model.encoded,
            (std::vector<cv::Size>{{64, 64}, {43, 43}, {43, 42}, {42, 43}, {42, 42}}));
  using Call = std::pair<std::size_t, bool>;
  EXPECT_EQ(model.calls, std::vector<Call>(5, Call{4, true}));
  // Prompts in crop pixels: the grid times the crop's size.
  ASSERT_EQ(model.prompts_seen.size(), 20u);
  EXPECT_EQ(model.prompts_seen[4].points[0], core::Vec2(10.75, 10.75));
  EXPECT_EQ(model.prompts_seen[11].points[0], core::Vec2(32.25, 31.5));
  EXPECT_EQ(stats.encodes, 5);
  EXPECT_EQ(stats.decodes, 20);
  EXPECT_EQ(stats.masks_decoded, 60);
  // Layer 0 keeps all 12 (its edges are the image's). In each crop of layer 1 only the prompt
  // next to the image corner keeps its discs: e.g. in crop (0, 0, 43, 43) the disc of radius 7
  // around (10.75, 10.75) spans x 4..17, 26 px from the inner edge x = 43, while the smallest
  // disc around (32.25, 10.75) ends at x = 35, 8 px from it.
  EXPECT_EQ(stats.after_crop_edge, 24);
  EXPECT_EQ(stats.after_nms, 24);
  ASSERT_EQ(masks.size(), 24u);
  expect_well_formed(masks, image.size());
  expect_chain(stats);
  const std::vector<core::Vec2> centres{{16, 16},       {48, 16},      {16, 48},      {48, 48},
                                        {10.75, 10.75}, {10.75, 53.5}, {53.5, 10.75}, {53.5, 53.5}};
  std::vector<int> found(centres.size(), 0);
  for (const Mask& m : masks)
    for (std::size_t i = 0; i < centres.size(); ++i)
      if ((box_centre(m) - centres[i]).norm() <= 0.5) ++found[i];
  EXPECT_EQ(found, std::vector<int>(centres.size(), 3));
}

TEST(Amg, CropNmsPrefersTheSmallerCrop) {
  FakeModel model;
  model.objects = {{{12, 12}}};
  model.c = 0.001;  // the whole image's masks predict a higher IoU than the crops'
  AmgConfig config = open_config(4);
  config.crop_n_layers = 1;
  config.crop_n_points_downscale_factor = 2;
  AmgStats stats;
  const cv::Mat image = coordinate_image(64, 64);
  const std::vector<Mask> masks = generate_masks(model, image, config, &stats);
  // Layer 0: 4 x 4 points; layer 1: 4 / 2 = 2 per side.
  using Call = std::pair<std::size_t, bool>;
  EXPECT_EQ(model.calls,
            (std::vector<Call>{{16, true}, {4, true}, {4, true}, {4, true}, {4, true}}));
  EXPECT_EQ(stats.decodes, 32);
  EXPECT_EQ(stats.masks_decoded, 96);
  // Every prompt finds the one object. Crop (0, 0, 43, 43) holds it, 24 px clear of its inner
  // edges; in the other three crops the masks are empty, and the empty box shifted to the crop's
  // corner lies on an inner edge.
  EXPECT_EQ(stats.after_crop_edge, 48 + 12);
  EXPECT_EQ(stats.after_nms, 3);
  ASSERT_EQ(masks.size(), 3u);
  expect_well_formed(masks, image.size());
  // The crop's copies win over the whole image's (1 / 43^2 > 1 / 64^2) despite their lower IoU
  // prediction: a[k] + 0.001 * 43.
  EXPECT_EQ(masks[0].box, cv::Rect(5, 5, 15, 15));
  EXPECT_NEAR(masks[0].score, 0.92 + 0.043, 1e-6);
  EXPECT_EQ(masks[1].box, cv::Rect(7, 7, 11, 11));
  EXPECT_NEAR(masks[1].score, 0.91 + 0.043, 1e-6);
  EXPECT_EQ(masks[2].box, cv::Rect(9, 9, 7, 7));
  EXPECT_NEAR(masks[2].score, 0.90 + 0.043, 1e-6);
}

TEST(Amg, ResultDoesNotDependOnTheBatchSize) {
  FakeModel model;
  model.objects = {{{16, 16}}, {{48, 16}}, {{16, 48}}, {{48, 48}}};
  model.b = 0.001;
  AmgConfig config = open_config(4);
  config.crop_n_layers = 1;
  const cv::Mat image = coordinate_image(64, 64);
  const std::vector<Mask> big = generate_masks(model, image, config);
  config.points_per_batch = 3;
  const std::vector<Mask> small = generate_masks(model, image, config);
  ASSERT_EQ(big.size(), small.size());
  ASSERT_FALSE(big.empty());
  for (std::size_t i = 0; i < big.size(); ++i) {
    EXPECT_EQ(big[i].box, small[i].box);
    EXPECT_EQ(big[i].area, small[i].area);
    EXPECT_EQ(big[i].score, small[i].score);
    EXPECT_EQ(cv::countNonZero(big[i].bitmap != small[i].bitmap), 0);
  }
}

TEST(Amg, SmallRegionsAreRemovedAndUnchangedMasksComeFirst) {
  FakeModel model;
  model.objects = {{{32, 32}, true, true}};
  AmgConfig config;  // the reference's thresholds: every mask here passes them
  config.points_per_side = 1;
  config.min_mask_region_area = 10;
  AmgStats stats;
  const cv::Mat image = coordinate_image(64, 64);
  const std::vector<Mask> masks = generate_masks(model, image, config, &stats);
  EXPECT_EQ(stats.after_stability, 3);
  EXPECT_EQ(stats.after_nms, 3);
  EXPECT_EQ(stats.masks, 3);
  ASSERT_EQ(masks.size(), 3u);
  expect_well_formed(masks, image.size());
  // Before: mask 2 (IoU 0.92) with an island, mask 1, mask 0 with a hole. Cleaned, the untouched
  // mask 1 scores 1 and leads; then 2 and 0 by index.
  EXPECT_EQ(masks[0].area, kArea5);
  EXPECT_EQ(masks[0].box, cv::Rect(27, 27, 11, 11));
  EXPECT_NEAR(masks[0].score, 0.91, 1e-6);
  EXPECT_EQ(masks[1].area, kArea7);  // 149 + 5 before
  EXPECT_EQ(masks[1].box, cv::Rect(25, 25, 15, 15));
  EXPECT_NEAR(masks[1].score, 0.92, 1e-6);
  EXPECT_EQ(masks[2].area, kArea3);  // 29 - 5 before
  EXPECT_EQ(masks[2].box, cv::Rect(29, 29, 7, 7));
  EXPECT_EQ(masks[2].bitmap.at<uchar>(32, 32), 255);

  // Without the step the masks come back as decoded, in IoU order.
  config.min_mask_region_area = 0;
  const std::vector<Mask> raw = generate_masks(model, image, config);
  ASSERT_EQ(raw.size(), 3u);
  EXPECT_EQ(raw[0].area, kArea7 + 5);
  EXPECT_EQ(raw[0].box, cv::Rect(25, 25, 20, 15));
  EXPECT_EQ(raw[2].area, kArea3 - 5);
}

TEST(Amg, SmallRegionNmsRunsAtTheLargerNmsThreshold) {
  FakeModel model;
  model.objects = {{{32, 32}, true, true}};
  AmgConfig config = open_config(1);
  config.min_mask_region_area = 10;
  // Before cleaning no two boxes overlap by more than 100 / 266 = 0.38; after it, the cleaned
  // mask 2 (box 25..39) overlaps the untouched mask 1 (27..37) by 100 / 196 = 0.51.
  config.box_nms_thresh = 0.45;
  config.crop_nms_thresh = 0.7;
  EXPECT_EQ(generate_masks(model, coordinate_image(64, 64), config).size(), 3u);
  config.crop_nms_thresh = 0.45;
  const std::vector<Mask> masks = generate_masks(model, coordinate_image(64, 64), config);
  ASSERT_EQ(masks.size(), 2u);
  EXPECT_EQ(masks[0].area, kArea5);
  EXPECT_EQ(masks[1].area, kArea3);
}

TEST(Amg, ScoresAreClampedToOne) {
  FakeModel model;
  model.a = {1.05, 1.06, 1.07};
  const std::vector<Mask> masks = generate_masks(model, coordinate_image(64, 64), open_config(1));
  ASSERT_EQ(masks.size(), 3u);
  for (const Mask& m : masks) EXPECT_EQ(m.score, 1.0);
}

TEST(Amg, MasksFromPromptsDecodesBoxesSingleMask) {
  FakeModel model;
  std::vector<Prompt> prompts(4);
  prompts[0].points = {{16, 16}};
  prompts[0].labels = {1};
  prompts[1].box = cv::Rect2d(30, 5, 20, 10);
  prompts[2].points = {{48, 48}};
  prompts[2].labels = {1};
  prompts[3].points = {{6, 50}};
  prompts[3].labels = {1};
  prompts[3].box = cv::Rect2d(0, 40, 12, 20);  // on the image's edge: no crop edge drops it
  const cv::Mat image = coordinate_image(64, 64);
  AmgConfig config;  // the reference's thresholds; every mask here passes them
  AmgStats stats;
  const std::vector<Mask> masks = masks_from_prompts(model, image, prompts, config, &stats);

  EXPECT_EQ(model.encoded, std::vector<cv::Size>{cv::Size(64, 64)});
  using Call = std::pair<std::size_t, bool>;
  EXPECT_EQ(model.calls, (std::vector<Call>{{2, true}, {2, false}}));
  ASSERT_EQ(model.prompts_seen.size(), 4u);
  EXPECT_EQ(model.prompts_seen[1].points, prompts[2].points);
  EXPECT_EQ(*model.prompts_seen[3].box, *prompts[3].box);
  EXPECT_EQ(model.prompts_seen[3].points, prompts[3].points);
  EXPECT_EQ(stats.encodes, 1);
  EXPECT_EQ(stats.decodes, 4);
  EXPECT_EQ(stats.masks_decoded, 3 + 1 + 3 + 1);
  EXPECT_EQ(stats.after_crop_edge, 8);
  EXPECT_EQ(stats.after_nms, 8);
  EXPECT_EQ(stats.masks, 8);
  ASSERT_EQ(masks.size(), 8u);
  expect_well_formed(masks, image.size());
  expect_chain(stats);
  // By IoU: masks 2 (0.92), masks 1 (0.91), then 0.9 shared by masks 0 and the boxes, in prompt
  // order although the boxes were decoded last.
  EXPECT_EQ(masks[0].box, cv::Rect(9, 9, 15, 15));
  EXPECT_EQ(masks[1].box, cv::Rect(41, 41, 15, 15));
  EXPECT_EQ(masks[2].box, cv::Rect(11, 11, 11, 11));
  EXPECT_EQ(masks[3].box, cv::Rect(43, 43, 11, 11));
  EXPECT_EQ(masks[4].box, cv::Rect(13, 13, 7, 7));
  EXPECT_EQ(masks[5].box, cv::Rect(30, 5, 20, 10));
  EXPECT_EQ(masks[5].area, 200);
  EXPECT_EQ(masks[6].box, cv::Rect(45, 45, 7, 7));
  EXPECT_EQ(masks[7].box, cv::Rect(0, 40, 12, 20));
  EXPECT_EQ(masks[7].area, 240);

  // One prompt per call: the kinds still decoded apart, the masks the same.
  FakeModel one;
  config.points_per_batch = 1;
  const std::vector<Mask> again = masks_from_prompts(one, image, prompts, config);
  EXPECT_EQ(one.calls, (std::vector<Call>{{1, true}, {1, true}, {1, false}, {1, false}}));
  ASSERT_EQ(again.size(), masks.size());
  for (std::size_t i = 0; i < masks.size(); ++i) EXPECT_EQ(again[i].box, masks[i].box);
}

TEST(Amg, MasksFromPromptsWithoutPromptsEncodesNothing) {
  FakeModel model;
  AmgStats stats;
  stats.encodes = 7;  // overwritten, not added to
  const std::vector<Mask> masks =
      masks_from_prompts(model, coordinate_image(64, 64), {}, AmgConfig{}, &stats);
  EXPECT_TRUE(masks.empty());
  EXPECT_TRUE(model.encoded.empty());
  EXPECT_TRUE(model.calls.empty());
  EXPECT_EQ(stats.encodes, 0);
  EXPECT_EQ(stats.decodes, 0);
  EXPECT_EQ(stats.masks, 0);
}

TEST(Amg, InvalidInputThrows) {
  FakeModel model;
  const cv::Mat image = coordinate_image(64, 64);
  AmgConfig config;
  config.points_per_side = 0;
  try {
    generate_masks(model, image, config);
    ADD_FAILURE() << "no error for points_per_side 0";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.location().field, "amg.points_per_side");
  }
  EXPECT_THROW(masks_from_prompts(model, image, {}, config), core::Error);
  config = AmgConfig{};
  config.box_nms_thresh = 1.5;
  EXPECT_THROW(generate_masks(model, image, config), core::Error);
  EXPECT_THROW(generate_masks(model, cv::Mat(), AmgConfig{}), core::Error);
  EXPECT_THROW(generate_masks(model, cv::Mat::zeros(64, 64, CV_8UC1), AmgConfig{}), core::Error);
  EXPECT_TRUE(model.encoded.empty());

  Prompt unlabelled;
  unlabelled.points = {{5, 5}};
  EXPECT_THROW(masks_from_prompts(model, image, {unlabelled}, AmgConfig{}), core::Error);
  // A model whose logits are not at the encoded image's size.
  model.wrong_size = true;
  EXPECT_THROW(generate_masks(model, image, open_config(1)), core::Error);
}

TEST(Amg, StatsAdd) {
  AmgStats a{1, 2, 3, 4, 5, 6, 7, 8};
  const AmgStats b{10, 20, 30, 40, 50, 60, 70, 80};
  a += b;
  EXPECT_EQ(a.encodes, 11);
  EXPECT_EQ(a.decodes, 22);
  EXPECT_EQ(a.masks_decoded, 33);
  EXPECT_EQ(a.after_iou, 44);
  EXPECT_EQ(a.after_stability, 55);
  EXPECT_EQ(a.after_crop_edge, 66);
  EXPECT_EQ(a.after_nms, 77);
  EXPECT_EQ(a.masks, 88);
}

}  // namespace
}  // namespace ctxmap::perception
