#include "ctxmap/bag/message_types.hpp"

#include <string_view>
#include <vector>

namespace ctxmap::bag {
namespace {

// The field lists of the ROS 2 message definitions (the interfaces' facts, comments left out).
constexpr std::string_view kTime = "int32 sec\nuint32 nanosec\n";
constexpr std::string_view kHeader = "builtin_interfaces/Time stamp\nstring frame_id\n";
constexpr std::string_view kVector3 = "float64 x\nfloat64 y\nfloat64 z\n";
constexpr std::string_view kPoint = "float64 x\nfloat64 y\nfloat64 z\n";
constexpr std::string_view kQuaternion = "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n";
constexpr std::string_view kPose =
    "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n";
constexpr std::string_view kPoseWithCovariance =
    "geometry_msgs/Pose pose\nfloat64[36] covariance\n";
constexpr std::string_view kTwist = "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n";
constexpr std::string_view kTwistWithCovariance =
    "geometry_msgs/Twist twist\nfloat64[36] covariance\n";
constexpr std::string_view kTransform =
    "geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n";
constexpr std::string_view kTransformStamped =
    "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n";
constexpr std::string_view kRegionOfInterest =
    "uint32 x_offset\nuint32 y_offset\nuint32 height\nuint32 width\nbool do_rectify\n";

struct Dependency {
  std::string_view name;  // as MCAP's ros2msg schemas spell it: "pkg/Name"
  std::string_view fields;
};

// MCAP's ros2msg layout: the type's own fields, then one "MSG: pkg/Name" block per dependency
// (each once, transitively), after a line of 80 '='.
std::string definition_text(std::string_view fields, const std::vector<Dependency>& deps) {
  std::string out(fields);
  for (const auto& d : deps) {
    out += std::string(80, '=') + "\nMSG: ";
    out += d.name;
    out += "\n";
    out += d.fields;
  }
  return out;
}

const std::vector<Dependency> kHeaderDeps = {{"std_msgs/Header", kHeader},
                                             {"builtin_interfaces/Time", kTime}};

std::vector<Dependency> with_header(std::vector<Dependency> deps) {
  deps.insert(deps.begin(), kHeaderDeps.begin(), kHeaderDeps.end());
  return deps;
}

}  // namespace

const std::string& MessageType<LaserScan>::definition() {
  static const std::string text = definition_text(
      "std_msgs/Header header\nfloat32 angle_min\nfloat32 angle_max\nfloat32 angle_increment\n"
      "float32 time_increment\nfloat32 scan_time\nfloat32 range_min\nfloat32 range_max\n"
      "float32[] ranges\nfloat32[] intensities\n",
      kHeaderDeps);
  return text;
}

const std::string& MessageType<Image>::definition() {
  static const std::string text = definition_text(
      "std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\n"
      "uint32 step\nuint8[] data\n",
      kHeaderDeps);
  return text;
}

const std::string& MessageType<CompressedImage>::definition() {
  static const std::string text =
      definition_text("std_msgs/Header header\nstring format\nuint8[] data\n", kHeaderDeps);
  return text;
}

const std::string& MessageType<CameraInfo>::definition() {
  static const std::string text = definition_text(
      "std_msgs/Header header\nuint32 height\nuint32 width\nstring distortion_model\n"
      "float64[] d\nfloat64[9] k\nfloat64[9] r\nfloat64[12] p\nuint32 binning_x\n"
      "uint32 binning_y\nsensor_msgs/RegionOfInterest roi\n",
      with_header({{"sensor_msgs/RegionOfInterest", kRegionOfInterest}}));
  return text;
}

const std::string& MessageType<Odometry>::definition() {
  static const std::string text = definition_text(
      "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
      "geometry_msgs/TwistWithCovariance twist\n",
      with_header({{"geometry_msgs/PoseWithCovariance", kPoseWithCovariance},
                   {"geometry_msgs/Pose", kPose},
                   {"geometry_msgs/Point", kPoint},
                   {"geometry_msgs/Quaternion", kQuaternion},
                   {"geometry_msgs/TwistWithCovariance", kTwistWithCovariance},
                   {"geometry_msgs/Twist", kTwist},
                   {"geometry_msgs/Vector3", kVector3}}));
  return text;
}

const std::string& MessageType<TfMessage>::definition() {
  static const std::string text =
      definition_text("geometry_msgs/TransformStamped[] transforms\n",
                      {{"geometry_msgs/TransformStamped", kTransformStamped},
                       {"std_msgs/Header", kHeader},
                       {"builtin_interfaces/Time", kTime},
                       {"geometry_msgs/Transform", kTransform},
                       {"geometry_msgs/Vector3", kVector3},
                       {"geometry_msgs/Quaternion", kQuaternion}});
  return text;
}

const std::string& MessageType<StringMessage>::definition() {
  static const std::string text = definition_text("string data\n", {});
  return text;
}

}  // namespace ctxmap::bag
