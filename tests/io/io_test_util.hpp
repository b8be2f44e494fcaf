#pragma once
// Shared fixtures for the io tests: temporary directories and a small synthetic recording.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <string>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/recording.hpp"
#include "temp_dir.hpp"

namespace ctxmap::io::test {

namespace fs = std::filesystem;

using TempDir = ctxmap::testing::TempDir;

inline RecordingInfo make_info(const std::string& scan_format = "binary",
                               const std::string& image_format = "png") {
  RecordingInfo info;
  info.name = "synthetic test";
  info.laser_rate_hz = 10.0;
  info.camera_rate_hz = 2.5;
  info.scan_format = scan_format;
  info.image_format = image_format;
  info.jpeg_quality = 90;
  auto& cal = info.calibration;
  cal.camera_name = "front_cam";
  cal.camera.width = 32;
  cal.camera.height = 24;
  cal.camera.fx = 30.1;
  cal.camera.fy = 30.2;
  cal.camera.cx = 15.5;
  cal.camera.cy = 11.5;
  cal.camera.distortion = {-0.1, 0.01, 0.001, -0.002, 0.0001};
  cal.base_to_camera = {0.2, 0.0, 1.1, 0.0, 0.1, -0.05};
  core::LaserSpec front;
  front.name = "front";
  front.extrinsics = {0.3, 0.0, 0.2, 0.0, 0.0, 0.0};
  front.angle_min = -1.0;
  front.angle_max = 1.0;
  front.angle_increment = 0.1;  // 21 beams
  front.range_min = 0.05;
  front.range_max = 20.0;
  core::LaserSpec rear = front;
  rear.name = "rear";
  rear.extrinsics = {-0.3, 0.0, 0.2, 0.0, 0.0, 3.141592653589793};
  rear.angle_increment = 0.25;  // 9 beams
  cal.lasers = {front, rear};
  return info;
}

inline std::vector<float> make_scan(int beams, int seed) {
  std::vector<float> r(beams);
  for (int i = 0; i < beams; ++i) r[i] = 0.5f + 0.123f * static_cast<float>((i * 7 + seed) % 31);
  if (beams > 3) {
    r[1] = std::numeric_limits<float>::quiet_NaN();
    r[2] = std::numeric_limits<float>::infinity();
  }
  return r;
}

inline cv::Mat make_image(const RecordingInfo& info, int seed) {
  cv::Mat img(info.calibration.camera.height, info.calibration.camera.width, CV_8UC3);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x)
      img.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>((x * 8 + seed) & 0xFF),
                                          static_cast<uchar>((y * 10 + seed * 3) & 0xFF),
                                          static_cast<uchar>((x * y + seed) & 0xFF));
  return img;
}

inline cv::Mat make_mask(const RecordingInfo& info, int seed) {
  cv::Mat m(info.calibration.camera.height, info.calibration.camera.width, CV_16UC1, cv::Scalar(0));
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x)
      if ((x + y + seed) % 5 == 0) m.at<std::uint16_t>(y, x) = (x < m.cols / 2) ? 1 : 65535;
  return m;
}

inline std::vector<GtObject> make_objects() {
  GtObject a;
  a.id = 1;
  a.name = "pallet_1";
  a.class_name = "pallet";
  a.movability = core::Movability::kMovable;
  a.aliases = {"box", "crate, wooden"};
  a.pose = {1.5, -2.25, 0.3};
  a.box_center = {1.5, -2.25, 0.075};
  a.box_size = {1.2, 0.8, 0.15};
  a.box_yaw = 0.3;
  a.footprint = {{1.0, -2.5}, {2.0, -2.5}, {2.0, -2.0}, {1.0, -2.0}};
  GtObject b;
  b.id = 65535;
  b.name = "shelf";
  b.class_name = "true";  // a YAML keyword as a value must survive quoting
  b.movability = core::Movability::kImmovable;
  b.carrier_id = 1;
  b.pose = {-3.0, 4.0, -1.0e-9};
  b.box_size = {0.5, 2.0, 1.8};
  return {a, b};
}

inline FrameData make_frame(const RecordingInfo& info, int i, bool with_gt) {
  FrameData f;
  f.stamp_ns = 1'700'000'000'000'000'000LL + i * 100'000'000LL - (i == 3 ? 250'000'000LL : 0);
  f.odom = {0.1 * i, -0.05 * i, 0.01 * i + 1e-12};
  const auto& lasers = info.calibration.lasers;
  f.scans.resize(lasers.size());
  for (std::size_t k = 0; k < lasers.size(); ++k)
    if (!(k == 1 && i == 2)) f.scans[k] = make_scan(lasers[k].beam_count(), i * 3 + int(k));
  if (i % 2 == 0) f.image = make_image(info, i);
  if (with_gt) {
    f.gt_pose = core::Pose2{0.1 * i + 0.001, -0.05 * i, 0.01 * i};
    if (!f.image.empty()) f.gt_mask = make_mask(info, i);
    f.gt_beams.resize(lasers.size());
    for (std::size_t k = 0; k < lasers.size(); ++k)
      if (!f.scans[k].empty()) {
        f.gt_beams[k].resize(f.scans[k].size());
        for (std::size_t b = 0; b < f.gt_beams[k].size(); ++b)
          f.gt_beams[k][b] = static_cast<std::uint16_t>(b % 3 == 0 ? 0 : (b % 2 ? 1 : 65535));
      }
  }
  return f;
}

inline constexpr int kFrames = 5;

// Writes the synthetic recording to `dir` (frames written in a scrambled order, as workers would).
inline void write_recording(const fs::path& dir, const RecordingInfo& info, bool with_gt,
                            bool overwrite = false) {
  RecordingWriter w(dir, info, with_gt, overwrite);
  for (int i : {3, 0, 4, 1, 2}) w.write_frame(i, make_frame(info, i, with_gt));
  if (with_gt) {
    w.set_objects(make_objects());
    w.write_gt_file("scene.yaml", "scene: test\n");
  }
  w.commit();
}

// Runs f and returns the core::Error it throws; fails the test if it throws nothing or another
// type.
template <class F>
core::Error expect_error(F&& f) {
  try {
    f();
  } catch (const core::Error& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected core::Error, got another exception: " << e.what();
    return core::Error("wrong exception type");
  }
  ADD_FAILURE() << "expected core::Error, nothing was thrown";
  return core::Error("nothing thrown");
}

inline std::string slurp(const fs::path& p) {
  return read_file(p);
}
inline void spit(const fs::path& p, const std::string& s) {
  write_file(p, s);
}

// Every regular file under dir, relative path -> bytes.
inline std::map<std::string, std::string> tree_bytes(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = slurp(e.path());
  return out;
}

}  // namespace ctxmap::io::test
