#pragma once
// A recording as a bag with the topics and frames of bag/conventions.hpp (what ctxmap export-bag
// writes), built here independently of export-bag: the importer's round trip is checked against
// the original recording. /tf_static goes last, as a latched topic may sit anywhere.
#include <fstream>
#include <sstream>

#include "bag/support/fake_bag.hpp"
#include "ctxmap/bag/conventions.hpp"
#include "ctxmap/io/recording.hpp"

namespace ctxmap::testing {

inline bag::Transform to_transform(const core::Iso3& t) {
  bag::Transform out;
  out.translation = {t.translation().x(), t.translation().y(), t.translation().z()};
  const Eigen::Quaterniond q(t.rotation());
  out.rotation = {q.x(), q.y(), q.z(), q.w()};
  return out;
}

inline bag::TransformStamped static_tf(const std::string& parent, const std::string& child,
                                       const core::Iso3& t) {
  bag::TransformStamped s;
  s.header.frame_id = parent;
  s.child_frame_id = child;
  s.transform = to_transform(t);
  return s;
}

inline bag::Odometry odometry(std::int64_t stamp, const std::string& frame,
                              const core::Pose2& p) {
  bag::Odometry o;
  o.header = {stamp, frame};
  o.child_frame_id = "base_link";
  o.pose.position = {p.x, p.y, 0.0};
  o.pose.orientation = {0.0, 0.0, std::sin(p.theta / 2), std::cos(p.theta / 2)};
  return o;
}

inline bag::LaserScan laser_scan(const core::LaserSpec& l, std::int64_t stamp,
                                 std::vector<float> ranges) {
  bag::LaserScan s;
  s.header = {stamp, std::string(bag::conventions::laser_frame(l.name))};
  s.angle_min = static_cast<float>(l.angle_min);
  s.angle_max = static_cast<float>(l.angle_max);
  s.angle_increment = static_cast<float>(l.angle_increment);
  s.range_min = static_cast<float>(l.range_min);
  s.range_max = static_cast<float>(l.range_max);
  s.ranges = std::move(ranges);
  return s;
}

inline bag::Image bgr_image(std::int64_t stamp, const cv::Mat& m, const std::string& encoding) {
  bag::Image im;
  im.header = {stamp, std::string(bag::conventions::kCameraOpticalFrame)};
  im.height = static_cast<std::uint32_t>(m.rows);
  im.width = static_cast<std::uint32_t>(m.cols);
  im.encoding = encoding;
  im.step = static_cast<std::uint32_t>(m.cols * m.elemSize());
  for (int r = 0; r < m.rows; ++r)
    im.data.insert(im.data.end(), m.ptr<std::uint8_t>(r), m.ptr<std::uint8_t>(r) + im.step);
  return im;
}

inline bag::CameraInfo camera_info(const core::Calibration& cal, std::int64_t stamp) {
  bag::CameraInfo ci;
  const auto& c = cal.camera;
  ci.header = {stamp, std::string(bag::conventions::kCameraOpticalFrame)};
  ci.width = static_cast<std::uint32_t>(c.width);
  ci.height = static_cast<std::uint32_t>(c.height);
  ci.distortion_model = "plumb_bob";
  ci.d = {c.distortion.k1, c.distortion.k2, c.distortion.p1, c.distortion.p2, c.distortion.k3};
  ci.k = {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1};
  return ci;
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

inline void add_frames(const io::Recording& rec, FakeBag& bag) {
  namespace cv = bag::conventions;
  const auto& cal = rec.calibration();
  const auto& gt = rec.ground_truth();
  for (std::size_t i = 0; i < rec.frames().size(); ++i) {
    const auto& f = rec.frames()[i];
    const std::int64_t t = f.stamp_ns;
    bag.add(std::string(cv::kOdom), t, odometry(t, "odom", f.odom));
    if (gt && !gt->poses.empty())
      bag.add(std::string(cv::kGtOdom), t, odometry(t, std::string(cv::kGtWorldFrame),
                                                    gt->poses[i]));
    for (std::size_t k = 0; k < cal.lasers.size(); ++k) {
      if (f.scans[k].empty()) continue;
      bag.add(cv::laser_topic(cal.lasers[k].name), t,
              laser_scan(cal.lasers[k], t, rec.load_scan(i, k).ranges));
      if (gt && gt->has_beams) {
        const auto ids = rec.load_gt_beams(i, k);
        bag::LaserScan b = laser_scan(cal.lasers[k], t, rec.load_scan(i, k).ranges);
        b.intensities.assign(ids.begin(), ids.end());
        bag.add(cv::gt_beams_topic(cal.lasers[k].name), t, b);
      }
    }
    if (!f.image.empty()) {
      bag.add(std::string(cv::kCameraImage), t, bgr_image(t, rec.load_image(i), "bgr8"));
      bag.add(std::string(cv::kCameraInfo), t, camera_info(cal, t));
      if (gt && gt->has_masks)
        bag.add(std::string(cv::kGtMask), t, bgr_image(t, rec.load_gt_mask(i), "mono16"));
    }
  }
}

inline void add_tf_static(const core::Calibration& cal, std::int64_t t, FakeBag& bag) {
  namespace cv = bag::conventions;
  bag::TfMessage tf;
  for (const auto& l : cal.lasers)
    tf.transforms.push_back(
        static_tf("base_link", cv::laser_frame(l.name), l.extrinsics.to_iso3()));
  tf.transforms.push_back(
      static_tf("base_link", std::string(cv::kCameraFrame), cal.base_to_camera.to_iso3()));
  tf.transforms.push_back(static_tf(std::string(cv::kCameraFrame),
                                    std::string(cv::kCameraOpticalFrame),
                                    core::body_from_optical()));
  bag.add(std::string(cv::kTfStatic), t, tf);
}

inline void recording_to_bag(const io::Recording& rec, FakeBag& bag) {
  namespace cv = bag::conventions;
  const std::int64_t t0 = rec.frames().front().stamp_ns;
  const std::int64_t t1 = rec.frames().back().stamp_ns;
  if (rec.ground_truth()) {
    bag::StringMessage objects;
    objects.data = read_text(rec.dir() / "gt/objects.yaml");
    bag.add(std::string(cv::kGtObjects), t0, objects);
    if (std::filesystem::exists(rec.dir() / "gt/scene.yaml")) {
      bag::StringMessage scene;
      scene.data = read_text(rec.dir() / "gt/scene.yaml");
      bag.add(std::string(cv::kGtScene), t0, scene);
    }
  }
  add_frames(rec, bag);
  add_tf_static(rec.calibration(), t1, bag);
}

}  // namespace ctxmap::testing
