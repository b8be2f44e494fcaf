// C++17 (cmake/ctxmap_ros1.cmake): includes the ROS 1 message headers. The payloads are read by
// ros::serialization (the deserializers generated for the message packages), never by hand.
#include "ctxmap/bag/ros1_messages.hpp"

#include <nav_msgs/Odometry.h>
#include <ros/serialization.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cstring>
#include <limits>

#include "ctxmap/core/error.hpp"

namespace ctxmap::bag::ros1 {
namespace {

namespace rs = ros::serialization;

// ros::serialization resizes a vector to the length its prefix claims before it checks that the
// bytes are there. This stream checks every vector's prefix against the bytes left (at the
// smallest serialized size of one element) first, so a corrupt length cannot allocate gigabytes.
class BoundedStream : public rs::IStream {
 public:
  BoundedStream(std::uint8_t* data, std::uint32_t size) : rs::IStream(data, size) {}

  template <class T>
  void next(T& value) {
    rs::deserialize(*this, value);
  }
  template <class T, class Alloc>
  void next(std::vector<T, Alloc>& values) {
    std::uint32_t count = 0;
    if (getLength() >= sizeof(count)) std::memcpy(&count, getData(), sizeof(count));
    const std::uint32_t element = std::max<std::uint32_t>(1, rs::serializationLength(T()));
    const std::uint64_t needed = std::uint64_t{count} * element + sizeof(count);
    if (needed > getLength())
      throw rs::StreamOverrunException("array of " + std::to_string(count) + " elements needs " +
                                       std::to_string(needed) + " bytes, " +
                                       std::to_string(getLength()) + " left");
    rs::deserialize(*this, values);
  }
};

template <class Msg>
Msg deserialize(const std::uint8_t* data, std::size_t size, const char* type) {
  const std::string what =
      std::string("ROS 1 ") + type + " payload of " + std::to_string(size) + " bytes: ";
  if (size > std::numeric_limits<std::uint32_t>::max()) throw core::Error(what + "too large");
  if (data == nullptr && size > 0) throw core::Error(what + "no data");
  Msg msg;
  // IStream only reads through its pointer; it takes it non-const.
  static std::uint8_t empty = 0;
  BoundedStream stream(data ? const_cast<std::uint8_t*>(data) : &empty,
                       static_cast<std::uint32_t>(size));
  try {
    stream.next(msg);
  } catch (const ros::Exception& e) {
    throw core::Error(what + "shorter than its message (" + e.what() + ")");
  } catch (const std::exception& e) {
    throw core::Error(what + e.what());
  }
  // ROS 1 messages are serialized exactly: trailing bytes mean the topic's type is not this one.
  if (stream.getLength() != 0)
    throw core::Error(what + std::to_string(stream.getLength()) + " bytes left after the message");
  return msg;
}

std::int64_t to_ns(const ros::Time& t) {
  return static_cast<std::int64_t>(t.toNSec());
}

void convert(const std_msgs::Header& in, Header& out) {
  out.stamp_ns = to_ns(in.stamp);
  out.frame_id = in.frame_id;
}

Vector3 convert(const geometry_msgs::Vector3& v) {
  return {v.x, v.y, v.z};
}
Vector3 convert(const geometry_msgs::Point& v) {
  return {v.x, v.y, v.z};
}
Quaternion convert(const geometry_msgs::Quaternion& q) {
  return {q.x, q.y, q.z, q.w};
}

template <class Array, std::size_t N>
void copy(const Array& in, std::array<double, N>& out) {
  std::copy(in.begin(), in.end(), out.begin());
}

}  // namespace

void decode(const std::uint8_t* data, std::size_t size, LaserScan& out) {
  const auto in = deserialize<sensor_msgs::LaserScan>(data, size, "sensor_msgs/LaserScan");
  convert(in.header, out.header);
  out.angle_min = in.angle_min;
  out.angle_max = in.angle_max;
  out.angle_increment = in.angle_increment;
  out.time_increment = in.time_increment;
  out.scan_time = in.scan_time;
  out.range_min = in.range_min;
  out.range_max = in.range_max;
  out.ranges.assign(in.ranges.begin(), in.ranges.end());
  out.intensities.assign(in.intensities.begin(), in.intensities.end());
}

void decode(const std::uint8_t* data, std::size_t size, Image& out) {
  const auto in = deserialize<sensor_msgs::Image>(data, size, "sensor_msgs/Image");
  convert(in.header, out.header);
  out.height = in.height;
  out.width = in.width;
  out.encoding = in.encoding;
  out.is_bigendian = in.is_bigendian;
  out.step = in.step;
  out.data.assign(in.data.begin(), in.data.end());
}

void decode(const std::uint8_t* data, std::size_t size, CompressedImage& out) {
  const auto in =
      deserialize<sensor_msgs::CompressedImage>(data, size, "sensor_msgs/CompressedImage");
  convert(in.header, out.header);
  out.format = in.format;
  out.data.assign(in.data.begin(), in.data.end());
}

void decode(const std::uint8_t* data, std::size_t size, CameraInfo& out) {
  const auto in = deserialize<sensor_msgs::CameraInfo>(data, size, "sensor_msgs/CameraInfo");
  convert(in.header, out.header);
  out.height = in.height;
  out.width = in.width;
  out.distortion_model = in.distortion_model;
  out.d.assign(in.D.begin(), in.D.end());
  copy(in.K, out.k);
  copy(in.R, out.r);
  copy(in.P, out.p);
  out.binning_x = in.binning_x;
  out.binning_y = in.binning_y;
  out.roi.x_offset = in.roi.x_offset;
  out.roi.y_offset = in.roi.y_offset;
  out.roi.height = in.roi.height;
  out.roi.width = in.roi.width;
  out.roi.do_rectify = in.roi.do_rectify != 0;
}

void decode(const std::uint8_t* data, std::size_t size, Odometry& out) {
  const auto in = deserialize<nav_msgs::Odometry>(data, size, "nav_msgs/Odometry");
  convert(in.header, out.header);
  out.child_frame_id = in.child_frame_id;
  out.pose.position = convert(in.pose.pose.position);
  out.pose.orientation = convert(in.pose.pose.orientation);
  copy(in.pose.covariance, out.pose_covariance);
  out.twist.linear = convert(in.twist.twist.linear);
  out.twist.angular = convert(in.twist.twist.angular);
  copy(in.twist.covariance, out.twist_covariance);
}

void decode(const std::uint8_t* data, std::size_t size, TfMessage& out) {
  const auto in = deserialize<tf2_msgs::TFMessage>(data, size, "tf2_msgs/TFMessage");
  out.transforms.clear();
  out.transforms.reserve(in.transforms.size());
  for (const geometry_msgs::TransformStamped& t : in.transforms) {
    TransformStamped& o = out.transforms.emplace_back();
    convert(t.header, o.header);
    o.child_frame_id = t.child_frame_id;
    o.transform.translation = convert(t.transform.translation);
    o.transform.rotation = convert(t.transform.rotation);
  }
}

void decode(const std::uint8_t* data, std::size_t size, StringMessage& out) {
  out.data = deserialize<std_msgs::String>(data, size, "std_msgs/String").data;
}

}  // namespace ctxmap::bag::ros1
