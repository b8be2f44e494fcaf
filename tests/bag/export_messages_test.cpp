#include "ctxmap/bag/export_messages.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "ctxmap/core/camera.hpp"
#include "ctxmap/core/error.hpp"

namespace ctxmap::bag::exported {
namespace {

Eigen::Matrix3d matrix(const Quaternion& q) {
  return Eigen::Quaterniond(q.w, q.x, q.y, q.z).toRotationMatrix();
}

TEST(ExportMessages, RpyQuaternionIsTheRotationOfXyzRpy) {
  const double angles[] = {-3.1, -1.5707963267948966, -0.4, 0.0, 0.2, 1.5707963267948966, 3.0};
  for (double roll : angles)
    for (double pitch : angles)
      for (double yaw : angles) {
        const Quaternion q = rpy_quaternion(roll, pitch, yaw);
        const Eigen::Matrix3d expected = core::rotation_rpy(roll, pitch, yaw);
        EXPECT_LT((matrix(q) - expected).cwiseAbs().maxCoeff(), 1e-15)
            << roll << " " << pitch << " " << yaw;
      }
  // A positive pitch tilts x down (REP-103, docs/recording-format.md).
  EXPECT_LT((matrix(rpy_quaternion(0, 0.3, 0)) * core::Vec3::UnitX()).z(), 0.0);
}

TEST(ExportMessages, YawQuaternionTurnsAboutZ) {
  const Quaternion q = yaw_quaternion(2.5);
  EXPECT_EQ(q.x, 0.0);
  EXPECT_EQ(q.y, 0.0);
  EXPECT_LT((matrix(q) - core::rotation_rpy(0, 0, 2.5)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((matrix(to_quaternion(core::body_from_optical().linear())) -
             core::body_from_optical().linear())
                .cwiseAbs()
                .maxCoeff(),
            1e-15);
}

TEST(ExportMessages, ImageFormatComesFromTheFirstBytes) {
  const std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0};
  const std::vector<std::uint8_t> jpeg = {0xff, 0xd8, 0xff, 0xe0};
  EXPECT_EQ(image_format(png, "a.jpg"), "png");
  EXPECT_EQ(image_format(jpeg, "a.png"), "jpeg");
  EXPECT_THROW(image_format(std::vector<std::uint8_t>{0xff, 0xd8}, "x"), core::Error);
  EXPECT_THROW(image_format(std::vector<std::uint8_t>{}, "x"), core::Error);
  try {
    image_format(std::vector<std::uint8_t>{'B', 'M', 0, 0}, "rec/images/000001.jpg");
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_EQ(std::string(e.what()).find("rec/images/000001.jpg"), 0u) << e.what();
  }
}

TEST(ExportMessages, Mono16IsLittleEndianRowByRow) {
  cv::Mat mask(2, 3, CV_16UC1);
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 3; ++c) mask.at<std::uint16_t>(r, c) = 0x0102 * (1 + c + 3 * r);
  // A view into a wider image: rows are not contiguous.
  cv::Mat wide(2, 5, CV_16UC1, cv::Scalar(0xffff));
  mask.copyTo(wide(cv::Rect(1, 0, 3, 2)));
  const Image im = mono16_image(wide(cv::Rect(1, 0, 3, 2)), 7);
  EXPECT_EQ(im.width, 3u);
  EXPECT_EQ(im.height, 2u);
  EXPECT_EQ(im.step, 6u);
  ASSERT_EQ(im.data.size(), 12u);
  for (int i = 0; i < 6; ++i) {
    const int v = 0x0102 * (1 + i);
    EXPECT_EQ(im.data[2 * i], v & 0xff);
    EXPECT_EQ(im.data[2 * i + 1], v >> 8);
  }
  EXPECT_THROW(mono16_image(cv::Mat(2, 2, CV_8UC1), 0), core::Error);
}

TEST(ExportMessages, Bgr8CopiesNonContiguousRows) {
  cv::Mat wide(3, 6, CV_8UC3);
  cv::randu(wide, 0, 255);
  const cv::Mat view = wide(cv::Rect(2, 0, 4, 3));
  const Image im = bgr8_image(view, 0);
  ASSERT_EQ(im.data.size(), 36u);
  const cv::Mat back(3, 4, CV_8UC3, const_cast<std::uint8_t*>(im.data.data()));
  EXPECT_EQ(cv::norm(back, view, cv::NORM_INF), 0.0);
  EXPECT_THROW(bgr8_image(cv::Mat(2, 2, CV_8UC1), 0), core::Error);
}

TEST(ExportMessages, ScanTimeFromTheRateAndNoTimeIncrement) {
  core::LaserSpec spec;
  spec.name = "front";
  spec.angle_min = -1.0;
  spec.angle_max = 1.0;
  spec.angle_increment = 0.5;
  spec.range_min = 0.1;
  spec.range_max = 20.0;
  const LaserScan with_rate = laser_scan(spec, 12.5, 5, {1.0f, 2.0f});
  EXPECT_EQ(with_rate.scan_time, 0.08f);
  EXPECT_EQ(with_rate.time_increment, 0.0f);
  EXPECT_EQ(with_rate.header.frame_id, "front_laser");
  EXPECT_EQ(laser_scan(spec, 0.0, 5, {}).scan_time, 0.0f);
  const LaserScan ids = beam_ids_scan(with_rate, {0, 65535});
  EXPECT_EQ(ids.intensities, (std::vector<float>{0.0f, 65535.0f}));
}

}  // namespace
}  // namespace ctxmap::bag::exported
