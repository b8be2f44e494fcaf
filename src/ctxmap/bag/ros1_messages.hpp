#pragma once
// ROS 1 payloads of the messages in ros_messages.hpp, deserialized through Debian's ROS 1 message
// libraries (sensor_msgs, nav_msgs, tf2_msgs, std_msgs), not by hand. Throws core::Error on a
// payload shorter than its message. This header is C++17 (no std::span): the files that include
// ROS 1 headers compile as C++17 (cmake/ctxmap_ros1.cmake).
#include <cstddef>
#include <cstdint>

#include "ctxmap/bag/ros_messages.hpp"

namespace ctxmap::bag::ros1 {

void decode(const std::uint8_t* data, std::size_t size, LaserScan& out);
void decode(const std::uint8_t* data, std::size_t size, Image& out);
void decode(const std::uint8_t* data, std::size_t size, CompressedImage& out);
void decode(const std::uint8_t* data, std::size_t size, CameraInfo& out);
void decode(const std::uint8_t* data, std::size_t size, Odometry& out);
void decode(const std::uint8_t* data, std::size_t size, TfMessage& out);
void decode(const std::uint8_t* data, std::size_t size, StringMessage& out);

}  // namespace ctxmap::bag::ros1
