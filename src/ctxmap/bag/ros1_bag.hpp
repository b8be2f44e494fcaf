#pragma once
// BagReader over a ROS 1 bag (.bag, format 2.0), through librosbag (ros1_bag_file.hpp). C++20
// header: it is included by code that never sees the ROS 1 headers.
#include <filesystem>
#include <memory>

#include "ctxmap/bag/bag.hpp"

namespace ctxmap::bag {

// Topics report the ROS 1 type spelling ("sensor_msgs/LaserScan"), Encoding::kRos1,
// message_encoding "ros1", schema_encoding "ros1msg" and the connection's message definition.
// Every error from librosbag (a corrupt, truncated or unindexed bag) is a one-line core::Error
// naming the file.
std::unique_ptr<BagReader> open_ros1_bag(const std::filesystem::path& path);

}  // namespace ctxmap::bag
