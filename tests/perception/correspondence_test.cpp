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

// The whole chain on the demo hall with ground-truth poses: keyframes, laser points, projection
// with the overlap filter, checked against the gt masks.
TEST(Correspondence, DemoHallKeptPointsLandOnTheirInstance) {
  const io::Recording rec = io::Recording::open(ctxmap::testing::demo_recording());
  ASSERT_TRUE(rec.ground_truth() && rec.ground_truth()->has_masks && rec.ground_truth()->has_beams);
  core::Trajectory poses;
  for (std::size_t f = 0; f < rec.frames().size(); ++f)
    poses.push_back(
        {rec.frames()[f].index, rec.frames()[f].stamp_ns, rec.ground_truth()->poses[f]});
  const auto keyframes = select_keyframes(rec, poses, {});
  ASSERT_GT(keyframes.size(), 10u);

  CorrespondenceStats before, after;
  std::size_t dropped = 0;
  for (std::size_t f : keyframes) {
    const auto pts = project_points(laser_points(rec, f), rec.calibration(), {});
    const cv::Mat mask = rec.load_gt_mask(f);
    before += correspondence_accuracy(pts, mask, rec.calibration().camera, false);
    after += correspondence_accuracy(pts, mask, rec.calibration().camera, true);
    for (const auto& p : pts) dropped += !p.kept;
  }
  std::printf(
      "demo hall, %zu keyframes of %zu frames: correspondence %.4f of %zu points before the "
      "overlap "
      "filter, %.4f of %zu kept after (%zu dropped)\n",
      keyframes.size(), rec.frames().size(), before.accuracy(), before.points, after.accuracy(),
      after.points, dropped);
  ASSERT_GT(after.points, 1000u);
  // Not 0.99: about 3% of the points lie on structure or objects that the camera sees covered by
  // a surface above the scan plane (which has no laser points to compare with), something a
  // laser-only overlap filter cannot detect. Measured 0.968 at the defaults.
  EXPECT_GE(after.accuracy(), 0.96);
  EXPECT_GE(after.accuracy(), before.accuracy());
}

}  // namespace
}  // namespace ctxmap::perception
