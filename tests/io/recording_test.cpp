#include "ctxmap/io/recording.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <thread>

#include "ctxmap/io/recording_layout.hpp"
#include "ctxmap/io/scan_file.hpp"
#include "io_test_util.hpp"

namespace ctxmap::io {
namespace {

namespace fs = std::filesystem;
using test::expect_error;
using test::TempDir;

void expect_same_ranges(const std::vector<float>& a, const std::vector<float>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(std::memcmp(&a[i], &b[i], sizeof(float)), 0) << "beam " << i;
}

void expect_info_equal(const RecordingInfo& a, const RecordingInfo& b) {
  EXPECT_EQ(a.format_version, b.format_version);
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.base_frame, b.base_frame);
  EXPECT_EQ(a.odom_frame, b.odom_frame);
  EXPECT_EQ(a.calibration, b.calibration);
  EXPECT_EQ(a.laser_rate_hz, b.laser_rate_hz);
  EXPECT_EQ(a.camera_rate_hz, b.camera_rate_hz);
  EXPECT_EQ(a.scan_format, b.scan_format);
  EXPECT_EQ(a.image_format, b.image_format);
  EXPECT_EQ(a.jpeg_quality, b.jpeg_quality);
}

void check_round_trip(const std::string& scan_format, const std::string& image_format) {
  TempDir tmp;
  const auto dir = tmp / "rec";
  const RecordingInfo info = test::make_info(scan_format, image_format);
  test::write_recording(dir, info, /*with_gt=*/true);

  const Recording r = Recording::open(dir);
  expect_info_equal(r.info(), info);
  ASSERT_EQ(r.frames().size(), static_cast<std::size_t>(test::kFrames));
  const std::string scan_ext = scan_format == "csv" ? ".csv" : ".scan";
  for (int i = 0; i < test::kFrames; ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    const FrameData in = test::make_frame(info, i, true);
    const FrameRecord& f = r.frames()[i];
    EXPECT_EQ(f.index, i);
    EXPECT_EQ(f.stamp_ns, in.stamp_ns);
    EXPECT_EQ(f.odom, in.odom);
    EXPECT_EQ(f.image.empty(), in.image.empty());
    if (!f.image.empty()) {
      EXPECT_EQ(f.image, layout::image_path(i, image_format));
    }
    ASSERT_EQ(f.scans.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
      EXPECT_EQ(f.scans[k].empty(), in.scans[k].empty());
      const core::Scan s = r.load_scan(i, k);
      EXPECT_EQ(s.stamp_ns, in.stamp_ns);
      expect_same_ranges(s.ranges, in.scans[k]);
      if (!f.scans[k].empty()) {
        EXPECT_TRUE(f.scans[k].ends_with(scan_ext)) << f.scans[k];
      }
      EXPECT_EQ(r.load_gt_beams(i, k), in.gt_beams[k]);
    }
    const cv::Mat img = r.load_image(i);
    EXPECT_EQ(img.empty(), in.image.empty());
    if (!img.empty()) {
      ASSERT_EQ(img.type(), CV_8UC3);
      ASSERT_EQ(img.size(), in.image.size());
      if (image_format == "png")
        EXPECT_EQ(cv::norm(img, in.image, cv::NORM_INF), 0.0);
      else
        EXPECT_LT(cv::norm(img, in.image, cv::NORM_L1) / img.total() / 3, 12.0);
    }
    const cv::Mat mask = r.load_gt_mask(i);
    EXPECT_EQ(mask.empty(), in.gt_mask.empty());
    if (!mask.empty()) {
      ASSERT_EQ(mask.type(), CV_16UC1);
      EXPECT_EQ(cv::norm(mask, in.gt_mask, cv::NORM_INF), 0.0);
    }
  }
  ASSERT_TRUE(r.ground_truth().has_value());
  const GroundTruth& gt = *r.ground_truth();
  EXPECT_TRUE(gt.has_masks);
  EXPECT_TRUE(gt.has_beams);
  ASSERT_EQ(gt.poses.size(), static_cast<std::size_t>(test::kFrames));
  for (int i = 0; i < test::kFrames; ++i)
    EXPECT_EQ(gt.poses[i], *test::make_frame(info, i, true).gt_pose);
  const auto objects = test::make_objects();
  ASSERT_EQ(gt.objects.size(), objects.size());
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const GtObject& a = gt.objects[i];
    const GtObject& b = objects[i];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.class_name, b.class_name);
    EXPECT_EQ(a.movability, b.movability);
    EXPECT_EQ(a.aliases, b.aliases);
    EXPECT_EQ(a.carrier_id, b.carrier_id);
    EXPECT_EQ(a.pose, b.pose);
    EXPECT_EQ(a.box_center, b.box_center);
    EXPECT_EQ(a.box_size, b.box_size);
    EXPECT_EQ(a.box_yaw, b.box_yaw);
    EXPECT_EQ(a.footprint, b.footprint);
  }
  ASSERT_NE(gt.find(65535), nullptr);
  EXPECT_EQ(gt.find(65535)->name, "shelf");
  EXPECT_EQ(gt.find(7), nullptr);
  EXPECT_EQ(test::slurp(dir / "gt/scene.yaml"), "scene: test\n");
}

TEST(Recording, RoundTripBinaryScansPngImages) {
  check_round_trip("binary", "png");
}
TEST(Recording, RoundTripCsvScansJpegImages) {
  check_round_trip("csv", "jpg");
}

TEST(Recording, WithoutGroundTruth) {
  TempDir tmp;
  const auto info = test::make_info();
  test::write_recording(tmp / "rec", info, /*with_gt=*/false);
  EXPECT_FALSE(fs::exists(tmp / "rec/gt"));
  const Recording r = Recording::open(tmp / "rec");
  EXPECT_FALSE(r.ground_truth().has_value());
  EXPECT_TRUE(r.load_gt_mask(0).empty());
  EXPECT_TRUE(r.load_gt_beams(0, 0).empty());
  expect_error([&] { r.load_scan(test::kFrames, 0); });
  expect_error([&] { r.load_scan(0, 2); });
}

TEST(Recording, FrameFilesFollowTheDocumentedLayout) {
  TempDir tmp;
  test::write_recording(tmp / "rec", test::make_info(), true);
  const auto d = tmp / "rec";
  for (const char* p : {"recording.yaml", "frames.csv", "gt/poses.csv", "gt/objects.yaml",
                        "images/000000.png", "scans/front/000003.scan", "scans/rear/000004.scan",
                        "gt/masks/000002.png", "gt/beams/rear/000001.beams"})
    EXPECT_TRUE(fs::is_regular_file(d / p)) << p;
  EXPECT_FALSE(fs::exists(d / "images/000001.png"));
  EXPECT_FALSE(fs::exists(d / "scans/rear/000002.scan"));
  const std::string frames = test::slurp(d / "frames.csv");
  EXPECT_TRUE(frames.starts_with(
      "index,stamp_ns,odom_x,odom_y,odom_theta,image,scan_front,scan_rear\n"
      "0,1700000000000000000,0,-0,1e-12,images/000000.png,scans/front/000000.scan,"
      "scans/rear/000000.scan\n"))
      << frames;
  EXPECT_NE(frames.find("\n2,1700000000200000000,"), std::string::npos);
  // Stamps going backwards (frame 3) are kept, not reordered.
  const Recording r = Recording::open(d);
  EXPECT_LT(r.frames()[3].stamp_ns, r.frames()[2].stamp_ns);
}

TEST(Recording, WriterIsByteDeterministic) {
  TempDir tmp;
  for (const char* images : {"jpg", "png"}) {
    const auto info = test::make_info("binary", images);
    const auto a = tmp / (std::string("a_") + images);
    const auto b = tmp / (std::string("b_") + images);
    test::write_recording(a, info, true);
    {
      // The second copy is written from several threads in a different order.
      RecordingWriter w(b, info, true);
      std::vector<std::thread> workers;
      for (int t = 0; t < 3; ++t)
        workers.emplace_back([&, t] {
          for (int i = test::kFrames - 1 - t; i >= 0; i -= 3)
            w.write_frame(i, test::make_frame(info, i, true));
        });
      for (auto& th : workers) th.join();
      w.set_objects(test::make_objects());
      w.write_gt_file("scene.yaml", "scene: test\n");
      w.commit();
    }
    const auto ta = test::tree_bytes(a);
    const auto tb = test::tree_bytes(b);
    EXPECT_EQ(ta.size(), tb.size());
    for (const auto& [name, bytes] : ta) {
      ASSERT_TRUE(tb.count(name)) << name;
      EXPECT_TRUE(bytes == tb.at(name)) << name << " differs";
    }
  }
}

TEST(Recording, WriterLeavesNothingWithoutCommit) {
  TempDir tmp;
  const auto info = test::make_info();
  fs::path staging;
  {
    RecordingWriter w(tmp / "rec", info, true);
    staging = w.staging_dir();
    EXPECT_TRUE(fs::is_directory(staging));
    w.write_frame(0, test::make_frame(info, 0, true));
  }
  EXPECT_FALSE(fs::exists(tmp / "rec"));
  EXPECT_FALSE(fs::exists(staging));
  EXPECT_TRUE(fs::is_empty(tmp.path()));
}

TEST(Recording, WriterRefusesExistingTargetUpFront) {
  TempDir tmp;
  fs::create_directories(tmp / "rec");
  const auto e = expect_error([&] { RecordingWriter w(tmp / "rec", test::make_info(), false); });
  EXPECT_EQ(e.location().file, (tmp / "rec").string());
  EXPECT_EQ(std::distance(fs::directory_iterator(tmp.path()), {}), 1);  // no staging dir made
  // With overwrite the old content is replaced.
  test::spit(tmp / "rec/old.txt", "old");
  test::write_recording(tmp / "rec", test::make_info(), false, /*overwrite=*/true);
  EXPECT_FALSE(fs::exists(tmp / "rec/old.txt"));
  Recording::open(tmp / "rec");
}

TEST(Recording, WriterRejectsBadFrames) {
  TempDir tmp;
  const auto info = test::make_info();
  RecordingWriter w(tmp / "rec", info, true);
  FrameData f = test::make_frame(info, 0, true);
  f.scans[0].pop_back();
  expect_error([&] { w.write_frame(0, f); });
  f = test::make_frame(info, 0, true);
  f.image = cv::Mat(10, 10, CV_8UC3);
  f.gt_mask = cv::Mat(10, 10, CV_16UC1);
  expect_error([&] { w.write_frame(0, f); });
  w.write_frame(0, test::make_frame(info, 0, true));
  expect_error([&] { w.write_frame(0, test::make_frame(info, 0, true)); });  // twice
  w.write_frame(2, test::make_frame(info, 2, true));
  const auto e = expect_error([&] { w.commit(); });  // frame 1 missing
  EXPECT_NE(std::string(e.what()).find("frame 1"), std::string::npos) << e.what();
  auto objects = test::make_objects();
  objects[1].id = objects[0].id;
  expect_error([&] { w.set_objects(objects); });
  expect_error([&] { w.write_gt_file("../escape.txt", ""); });
  expect_error([&] { w.write_gt_file("poses.csv", ""); });
}

TEST(Recording, WriterRejectsInvalidInfo) {
  TempDir tmp;
  auto info = test::make_info();
  info.calibration.lasers[1].name = "front";
  EXPECT_NE(std::string(expect_error([&] { RecordingWriter w(tmp / "r", info, false); }).what())
                .find("duplicate"),
            std::string::npos);
  info = test::make_info();
  info.image_format = "bmp";
  expect_error([&] { RecordingWriter w(tmp / "r", info, false); });
  EXPECT_FALSE(fs::exists(tmp / "r"));
}

// format_version follows the content: 2 only for a rational_polynomial lens (k4..k6), so
// recordings without one stay byte-identical to version 1.
TEST(RecordingVersion, RationalLensIsWrittenAsVersion2AndReadsBack) {
  TempDir tmp;
  RecordingInfo info = test::make_info();
  info.calibration.camera.distortion.k4 = 0.1;
  info.calibration.camera.distortion.k5 = -0.02;
  info.calibration.camera.distortion.k6 = 0.004;
  test::write_recording(tmp / "rec", info, /*with_gt=*/false);
  const std::string yaml = test::slurp(tmp / "rec" / "recording.yaml");
  EXPECT_NE(yaml.find("format_version: 2\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find(", k4: 0.1, k5: -0.02, k6: 0.004}"), std::string::npos) << yaml;
  const Recording r = Recording::open(tmp / "rec");
  EXPECT_EQ(r.info().format_version, 2);
  EXPECT_EQ(r.calibration().camera.distortion, info.calibration.camera.distortion);
}

TEST(RecordingVersion, PlumbBobLensStaysVersion1AndVersion2FilesRead) {
  TempDir tmp;
  RecordingInfo info = test::make_info();
  info.format_version = 2;  // asked for, but nothing in the recording needs it
  test::write_recording(tmp / "rec", info, /*with_gt=*/false);
  const auto yaml_path = tmp / "rec" / "recording.yaml";
  std::string yaml = test::slurp(yaml_path);
  EXPECT_NE(yaml.find("format_version: 1\n"), std::string::npos) << yaml;
  EXPECT_EQ(yaml.find("k4"), std::string::npos) << yaml;
  EXPECT_EQ(Recording::open(tmp / "rec").info().format_version, 1);
  // A version 2 file may spell out zero k4..k6, or leave them out.
  yaml.replace(yaml.find("format_version: 1"), 17, "format_version: 2");
  test::spit(yaml_path, yaml);
  EXPECT_EQ(Recording::open(tmp / "rec").info().format_version, 2);
  yaml.replace(yaml.find("k3: 0.0001}"), 11, "k3: 0.0001, k5: 0}");
  test::spit(yaml_path, yaml);
  const Recording r = Recording::open(tmp / "rec");
  EXPECT_EQ(r.calibration().camera.distortion, info.calibration.camera.distortion);
}

}  // namespace
}  // namespace ctxmap::io
