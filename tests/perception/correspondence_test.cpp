#include "ctxmap/perception/correspondence.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include "ctxmap/core/error.hpp"
#include "ctxmap/perception/keyframes.hpp"
#include "ctxmap/perception/laser_points.hpp"
#include "demo_recording.hpp"

namespace ctxmap::perception {
namespace {

ProjectedPoint projected(double u, double v, int gt, bool kept = true) {
  ProjectedPoint p;
  p.point.gt_instance = gt;
  p.pixel = core::Vec2(u, v);
  p.kept = kept;
  return p;
}

TEST(Correspondence, CountsAgreeingPixels) {
  core::CameraModel cam = core::CameraModel::from_fov(8, 6, 1.0);
  cv::Mat mask(6, 8, CV_16UC1, cv::Scalar(0));
  mask.at<std::uint16_t>(2, 3) = 5;
  const std::vector<ProjectedPoint> pts = {
      projected(3.4, 1.6, 5),         // rounds to (3, 2): agrees
      projected(3.6, 2.0, 5),         // rounds to (4, 2): structure there
      projected(0.0, 0.0, 0),         // agrees
      projected(1.0, 1.0, -1),        // unknown instance: ignored
      projected(3.0, 2.0, 0, false),  // dropped by the filter, disagrees
  };
  const auto all = correspondence_accuracy(pts, mask, cam, false);
  EXPECT_EQ(all.points, 4u);
  EXPECT_EQ(all.agree, 2u);
  EXPECT_DOUBLE_EQ(all.accuracy(), 0.5);
  const auto kept = correspondence_accuracy(pts, mask, cam, true);
  EXPECT_EQ(kept.points, 3u);
  EXPECT_EQ(kept.agree, 2u);
  EXPECT_EQ(CorrespondenceStats{}.accuracy(), 0.0);
}

TEST(Correspondence, MaskSizeMustMatchCamera) {
  core::CameraModel cam = core::CameraModel::from_fov(8, 6, 1.0);
  EXPECT_THROW(correspondence_accuracy({}, cv::Mat(6, 9, CV_16UC1, cv::Scalar(0)), cam, true),
               core::Error);
  EXPECT_THROW(correspondence_accuracy({}, cv::Mat(6, 8, CV_8UC1, cv::Scalar(0)), cam, true),
               core::Error);
  EXPECT_THROW(correspondence_accuracy({}, cv::Mat(), cam, true), core::Error);
}

struct ChainResult {
  CorrespondenceStats before, after;
  std::size_t keyframes = 0;
};

// The whole chain with ground-truth poses: keyframes, laser points, projection with the overlap
// filter, checked against the gt masks.
ChainResult correspondence_over_keyframes(const io::Recording& rec, const ProjectionConfig& cfg) {
  core::Trajectory poses;
  for (std::size_t f = 0; f < rec.frames().size(); ++f)
    poses.push_back(
        {rec.frames()[f].index, rec.frames()[f].stamp_ns, rec.ground_truth()->poses[f]});
  ChainResult r;
  const auto keyframes = select_keyframes(rec, poses, {});
  r.keyframes = keyframes.size();
  for (std::size_t f : keyframes) {
    const auto pts = project_points(laser_points(rec, f), rec.calibration(), cfg);
    const cv::Mat mask = rec.load_gt_mask(f);
    r.before += correspondence_accuracy(pts, mask, rec.calibration().camera, false);
    r.after += correspondence_accuracy(pts, mask, rec.calibration().camera, true);
  }
  return r;
}

TEST(Correspondence, DemoHallKeptPointsLandOnTheirInstance) {
  const io::Recording rec = io::Recording::open(ctxmap::testing::demo_recording());
  ASSERT_TRUE(rec.ground_truth() && rec.ground_truth()->has_masks && rec.ground_truth()->has_beams);
  const ChainResult r = correspondence_over_keyframes(rec, {});
  std::printf(
      "demo hall, %zu keyframes: correspondence %.4f of %zu points without the overlap "
      "filter, %.4f of %zu kept with it\n",
      r.keyframes, r.before.accuracy(), r.before.points, r.after.accuracy(), r.after.points);
  ASSERT_GT(r.keyframes, 10u);
  ASSERT_GT(r.after.points, 10000u);
  // The rest are mostly beams that graze an object's edge and land a pixel beside its mask.
  EXPECT_GE(r.after.accuracy(), 0.99);
  EXPECT_GT(r.after.accuracy(), r.before.accuracy());
  // Bought with points the camera may see (behind objects lower than occluder_height), not most
  // of them.
  EXPECT_GT(static_cast<double>(r.after.points) / r.before.points, 0.75);
}

// Camera 0.9 m beside and 0.5 m above a single laser: without the filter a sixth of the points land
// on something else in the image.
TEST(Correspondence, StrongParallaxSceneFilterRaisesAccuracy) {
  const io::Recording rec =
      io::Recording::open(ctxmap::testing::private_recording("parallax_test.yaml"));
  const ChainResult r = correspondence_over_keyframes(rec, {});
  ProjectionConfig image_test_only;
  image_test_only.occluder_height = 0.0;
  const ChainResult paper = correspondence_over_keyframes(rec, image_test_only);
  std::printf(
      "parallax scene: correspondence %.4f without the filter, %.4f with the image "
      "neighbourhood test alone, %.4f with the surface test (%zu of %zu points kept)\n",
      r.before.accuracy(), paper.after.accuracy(), r.after.accuracy(), r.after.points,
      r.before.points);
  ASSERT_GT(r.after.points, 2000u);
  EXPECT_GT(r.after.accuracy(), r.before.accuracy() + 0.05);
  EXPECT_GT(r.after.accuracy(), paper.after.accuracy() + 0.05);
}

}  // namespace
}  // namespace ctxmap::perception
