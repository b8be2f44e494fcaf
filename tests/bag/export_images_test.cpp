// Export of camera images, camera info, the static transforms and the ground truth.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "ctxmap/bag/conventions.hpp"
#include "ctxmap/bag/export.hpp"
#include "ctxmap/bag/export_messages.hpp"
#include "ctxmap/core/calibration.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/recording.hpp"
#include "export_support.hpp"

namespace ctxmap::bag {
namespace {

using testing::CapturingWriter;

CapturingWriter export_to_memory(const io::Recording& rec, bool jpeg_images = true) {
  CapturingWriter w;
  ExportOptions options;
  options.jpeg_images = jpeg_images;
  export_bag(rec, w, options);
  return w;
}

std::vector<std::size_t> image_frames(const io::Recording& rec) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < rec.frames().size(); ++i)
    if (!rec.frames()[i].image.empty()) out.push_back(i);
  return out;
}

void expect_compressed_images_are_the_files(const std::string& image_format,
                                            const std::string& expected_format) {
  const io::Recording rec = io::Recording::open(testing::small_recording(image_format));
  const auto images =
      export_to_memory(rec).decoded<CompressedImage>("/camera/image_raw/compressed");
  const auto frames = image_frames(rec);
  ASSERT_EQ(images.size(), frames.size());
  ASSERT_FALSE(frames.empty());
  for (std::size_t n = 0; n < frames.size(); ++n) {
    const io::FrameRecord& f = rec.frames()[frames[n]];
    const std::string file = io::read_file(rec.dir() / f.image);
    EXPECT_EQ(images[n].format, expected_format);
    ASSERT_EQ(images[n].data.size(), file.size());
    EXPECT_EQ(std::memcmp(images[n].data.data(), file.data(), file.size()), 0) << f.image;
    EXPECT_EQ(images[n].header.stamp_ns, f.stamp_ns);
    EXPECT_EQ(images[n].header.frame_id, "camera_optical_frame");
  }
}

TEST(ExportImages, JpegModeCarriesTheJpegFilesUnchanged) {
  expect_compressed_images_are_the_files("jpg", "jpeg");
}

TEST(ExportImages, JpegModeCarriesPngFilesUnchangedAsPng) {
  expect_compressed_images_are_the_files("png", "png");
}

TEST(ExportImages, RawModeWritesTheDecodedPixelsAsBgr8) {
  const io::Recording rec = io::Recording::open(testing::small_recording());
  const CapturingWriter w = export_to_memory(rec, false);
  EXPECT_EQ(w.find("/camera/image_raw/compressed"), nullptr);
  const auto images = w.decoded<Image>("/camera/image_raw");
  const auto frames = image_frames(rec);
  ASSERT_EQ(images.size(), frames.size());
  for (std::size_t n = 0; n < frames.size(); ++n) {
    const cv::Mat bgr = rec.load_image(frames[n]);
    const Image& im = images[n];
    EXPECT_EQ(im.encoding, "bgr8");
    ASSERT_EQ(im.width, static_cast<std::uint32_t>(bgr.cols));
    ASSERT_EQ(im.height, static_cast<std::uint32_t>(bgr.rows));
    EXPECT_EQ(im.step, 3 * im.width);
    EXPECT_EQ(im.is_bigendian, 0);
    ASSERT_EQ(im.data.size(), std::size_t{im.step} * im.height);
    const cv::Mat decoded(bgr.rows, bgr.cols, CV_8UC3, const_cast<std::uint8_t*>(im.data.data()));
    EXPECT_EQ(cv::norm(decoded, bgr, cv::NORM_INF), 0.0) << "frame " << frames[n];
    EXPECT_EQ(im.header.stamp_ns, rec.frames()[frames[n]].stamp_ns);
    EXPECT_EQ(im.header.frame_id, "camera_optical_frame");
  }
}

TEST(ExportImages, CameraInfoIsThePlumbBobCalibration) {
  const io::Recording rec = io::Recording::open(testing::small_recording());
  const auto infos = export_to_memory(rec).decoded<CameraInfo>("/camera/camera_info");
  const auto frames = image_frames(rec);
  ASSERT_EQ(infos.size(), frames.size());
  const core::CameraModel& cam = rec.calibration().camera;
  for (std::size_t n = 0; n < frames.size(); ++n) {
    const CameraInfo& info = infos[n];
    EXPECT_EQ(info.header.stamp_ns, rec.frames()[frames[n]].stamp_ns);
    EXPECT_EQ(info.header.frame_id, "camera_optical_frame");
    EXPECT_EQ(info.width, static_cast<std::uint32_t>(cam.width));
    EXPECT_EQ(info.height, static_cast<std::uint32_t>(cam.height));
    EXPECT_EQ(info.distortion_model, "plumb_bob");
    const auto& d = cam.distortion;
    EXPECT_EQ(info.d, (std::vector<double>{d.k1, d.k2, d.p1, d.p2, d.k3}));
    EXPECT_EQ(info.k, (std::array<double, 9>{cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1}));
    EXPECT_EQ(info.r, (std::array<double, 9>{1, 0, 0, 0, 1, 0, 0, 0, 1}));
    EXPECT_EQ(info.p,
              (std::array<double, 12>{cam.fx, 0, cam.cx, 0, 0, cam.fy, cam.cy, 0, 0, 0, 1, 0}));
  }
}

core::Iso3 to_iso3(const Transform& t) {
  core::Iso3 out = core::Iso3::Identity();
  const Quaternion& q = t.rotation;
  out.linear() = Eigen::Quaterniond(q.w, q.x, q.y, q.z).toRotationMatrix();
  out.translation() = core::Vec3(t.translation.x, t.translation.y, t.translation.z);
  return out;
}

core::Calibration tilted_calibration() {
  core::Calibration cal = io::Recording::open(testing::small_recording()).calibration();
  cal.base_to_camera = {0.25, -0.05, 1.1, 0.03, 0.1, -0.2};
  cal.lasers.at(0).extrinsics = {0.35, 0.01, 0.2, 0.02, -0.04, 0.7};
  cal.lasers.at(1).extrinsics = {-0.35, 0.0, 0.2, 3.1, 0.05, 3.141592653589793};
  return cal;
}

TEST(ExportImages, TfStaticComposesToTheCalibrationsExtrinsics) {
  const core::Calibration cal = tilted_calibration();
  const TfMessage tf = exported::static_transforms(cal, 42);
  std::map<std::string, std::pair<std::string, core::Iso3>> parent_of;
  for (const TransformStamped& t : tf.transforms) {
    EXPECT_EQ(t.header.stamp_ns, 42);
    const Quaternion& q = t.transform.rotation;
    EXPECT_NEAR(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w, 1.0, 1e-15);
    parent_of[t.child_frame_id] = {t.header.frame_id, to_iso3(t.transform)};
  }
  ASSERT_EQ(parent_of.size(), cal.lasers.size() + 2);
  // Chains each frame up to base_link, as tf does.
  const auto in_base = [&](std::string frame) {
    core::Iso3 t = core::Iso3::Identity();
    for (int hops = 0; frame != "base_link"; ++hops) {
      EXPECT_LT(hops, 5) << "no chain to base_link";
      if (hops >= 5 || !parent_of.count(frame)) return t;
      t = parent_of.at(frame).second * t;
      frame = parent_of.at(frame).first;
    }
    return t;
  };
  for (const core::LaserSpec& l : cal.lasers)
    EXPECT_TRUE(in_base(l.name + "_laser").isApprox(l.extrinsics.to_iso3(), 1e-12)) << l.name;
  EXPECT_TRUE(in_base("camera_link").isApprox(cal.base_to_camera.to_iso3(), 1e-12));
  const core::Iso3 optical = in_base("camera_optical_frame");
  EXPECT_LT((optical.matrix() - cal.optical_from_base().inverse().matrix()).cwiseAbs().maxCoeff(),
            1e-12);
  EXPECT_EQ(parent_of.at("camera_optical_frame").first, "camera_link");
  // The ROS optical convention: z forward (= body x), x right (= -body y), y down (= -body z).
  const Eigen::Matrix3d r = parent_of.at("camera_optical_frame").second.linear();
  EXPECT_LT((r.col(2) - core::Vec3::UnitX()).norm(), 1e-15);
  EXPECT_LT((r.col(0) + core::Vec3::UnitY()).norm(), 1e-15);
  EXPECT_LT((r.col(1) + core::Vec3::UnitZ()).norm(), 1e-15);
}

TEST(ExportImages, TfStaticOfTheBagIsTheRecordingsCalibration) {
  const io::Recording rec = io::Recording::open(testing::small_recording());
  const auto tf = export_to_memory(rec).decoded<TfMessage>("/tf_static");
  ASSERT_EQ(tf.size(), 1u);
  const TfMessage direct = exported::static_transforms(rec.calibration(), rec.frames()[0].stamp_ns);
  ASSERT_EQ(tf[0].transforms.size(), direct.transforms.size());
  for (std::size_t i = 0; i < direct.transforms.size(); ++i) {
    EXPECT_EQ(tf[0].transforms[i].header.frame_id, direct.transforms[i].header.frame_id);
    EXPECT_EQ(tf[0].transforms[i].child_frame_id, direct.transforms[i].child_frame_id);
    EXPECT_TRUE(to_iso3(tf[0].transforms[i].transform)
                    .isApprox(to_iso3(direct.transforms[i].transform), 1e-15));
  }
}

}  // namespace
}  // namespace ctxmap::bag
