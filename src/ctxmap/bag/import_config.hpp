#pragma once
// The `import:` section: how a ROS bag becomes a recording (ctxmap import, ctxmap run --bag).
// Every key is optional: topics are auto-detected by type, the robot model comes from /tf_static
// and CameraInfo, and these keys pick between candidates or supply what the bag lacks.

#include <string>
#include <vector>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/geometry.hpp"

namespace ctxmap::bag {

// Intrinsics for a bag without CameraInfo (fx = 0: not given).
struct ImportCamera {
  int width = 0;  // [px]
  int height = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;
  bool given() const { return fx > 0.0; }
};

template <class V>
void visit_fields(V& v, ImportCamera& c) {
  using core::at_least;
  v.field("width", c.width, "image width [px], 0 = not given", at_least(0));
  v.field("height", c.height, "image height [px], 0 = not given", at_least(0));
  v.field("fx", c.fx, "focal length [px]; 0 = not given (CameraInfo is used)", at_least(0.0));
  v.field("fy", c.fy, "focal length [px]", at_least(0.0));
  v.field("cx", c.cx, "principal point [px] (pixel centres at integers)");
  v.field("cy", c.cy, "principal point [px]");
  v.field("k1", c.k1, "plumb_bob distortion");
  v.field("k2", c.k2, "plumb_bob distortion");
  v.field("p1", c.p1, "plumb_bob distortion");
  v.field("p2", c.p2, "plumb_bob distortion");
  v.field("k3", c.k3, "plumb_bob distortion");
  v.rule("fy", c.fx == 0.0 || c.fy > 0.0, "must be > 0 when fx is given");
  v.rule("width", c.fx == 0.0 || (c.width > 0 && c.height > 0),
         "width and height must be > 0 when fx is given");
}

// A frame's pose in the base frame, for frames that /tf_static does not connect.
struct ImportExtrinsic {
  std::string frame;  // the sensor's header frame_id (a laser frame, the camera optical frame)
  core::XyzRpy pose;  // that frame in the base frame (the optical frame for the camera)
};

template <class V>
void visit_fields(V& v, ImportExtrinsic& e) {
  v.required("frame", e.frame, "frame_id of the sensor's messages");
  v.section("pose", e.pose, "the frame in the base frame");
}

struct ImportConfig {
  // Topic choice; empty = auto-detect by type (one candidate, or the ctxmap export-bag names).
  std::vector<std::string> laser_topics;  // the first is the primary laser
  std::string image_topic;                // sensor_msgs/Image or CompressedImage
  std::string camera_info_topic;
  std::string odom_topic;  // nav_msgs/Odometry; "/tf" = odometry from odom_frame -> base_frame
  std::vector<std::string> laser_names;  // recording laser names, by laser_topics order
  std::string base_frame = "base_link";
  std::string odom_frame = "odom";
  // Synchronisation; 0 = half the primary laser's median scan period.
  double laser_sync_tolerance_s = 0.0;
  double image_sync_tolerance_s = 0.0;
  // How long (in header time past a frame) a message of another sensor may still arrive for it.
  double sync_window_s = 1.0;
  // A frame further than this from the first/last odometry sample is dropped.
  double odom_extrapolation_s = 0.05;
  ImportCamera camera;
  std::vector<ImportExtrinsic> extrinsics;
  bool ground_truth = true;  // read the /ground_truth/* topics when the bag has them
  std::string name;          // recording name, "" = the bag's file name
};

template <class V>
void visit_fields(V& v, ImportConfig& c) {
  using core::above;
  using core::at_least;
  v.field("laser_topics", c.laser_topics,
          "LaserScan topics to import, primary (frame clock) first; [] = auto-detect");
  v.field("image_topic", c.image_topic, "Image or CompressedImage topic; \"\" = auto-detect");
  v.field("camera_info_topic", c.camera_info_topic, "CameraInfo topic; \"\" = auto-detect");
  v.field("odom_topic", c.odom_topic,
          "nav_msgs/Odometry topic, or /tf for odom_frame -> base_frame; \"\" = auto-detect");
  v.field("laser_names", c.laser_names,
          "recording names of the lasers in laser_topics order; [] = from the topic names");
  v.field("base_frame", c.base_frame, "the robot body frame of /tf");
  v.field("odom_frame", c.odom_frame, "the odometry frame of /tf");
  v.field("laser_sync_tolerance_s", c.laser_sync_tolerance_s,
          "max header-stamp difference of another laser's scan to its frame [s]; 0 = half the "
          "primary laser's scan period",
          at_least(0.0));
  v.field("image_sync_tolerance_s", c.image_sync_tolerance_s,
          "max header-stamp difference of an image to its frame [s]; 0 = half the primary "
          "laser's scan period",
          at_least(0.0));
  v.field("sync_window_s", c.sync_window_s,
          "how far (header time) past a frame other sensors' messages are still waited for [s]",
          above(0.0));
  v.field("odom_extrapolation_s", c.odom_extrapolation_s,
          "frames further than this before the first / after the last odometry sample are "
          "dropped [s]",
          at_least(0.0));
  v.section("camera", c.camera, "intrinsics for a bag without CameraInfo");
  v.list("extrinsics", c.extrinsics, "poses of sensor frames that /tf_static does not give");
  v.field("ground_truth", c.ground_truth, "import the /ground_truth/* topics when present");
  v.field("name", c.name, "recording name; \"\" = the bag's file name");
  v.rule("laser_names", c.laser_names.empty() || c.laser_names.size() == c.laser_topics.size(),
         "must name every laser of laser_topics (or be empty)");
}

}  // namespace ctxmap::bag
