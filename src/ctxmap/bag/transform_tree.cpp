// C++17 (cmake/ctxmap_ros1.cmake): includes tf2 and the ROS 1 geometry messages.
#include "ctxmap/bag/transform_tree.hpp"

#include <console_bridge/console.h>
#include <geometry_msgs/TransformStamped.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>

namespace ctxmap::bag {
namespace {

// tf2's setTransform reports why it refused a transform only through console_bridge (and returns
// false). This handler, installed once for the process, keeps that text for the thread that is
// inside add(), and passes every other message on to the handler it replaced.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  explicit CaptureHandler(console_bridge::OutputHandler* previous) : previous_(previous) {}
  void log(const std::string& text, console_bridge::LogLevel level, const char* filename,
           int line) override {
    if (capture_ != nullptr) {
      if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
        if (!capture_->empty()) *capture_ += "; ";
        *capture_ += text;
      }
      return;
    }
    if (previous_ != nullptr) previous_->log(text, level, filename, line);
  }
  static thread_local std::string* capture_;

 private:
  console_bridge::OutputHandler* previous_;
};
thread_local std::string* CaptureHandler::capture_ = nullptr;

void install_capture_handler() {
  static std::once_flag once;
  std::call_once(once, [] {
    // Leaked on purpose: console_bridge keeps the raw pointer until the process ends.
    console_bridge::useOutputHandler(new CaptureHandler(console_bridge::getOutputHandler()));
  });
}

// Sets CaptureHandler's target for the duration of one tf2 call.
class ScopedCapture {
 public:
  explicit ScopedCapture(std::string* into) { CaptureHandler::capture_ = into; }
  ~ScopedCapture() { CaptureHandler::capture_ = nullptr; }
  ScopedCapture(const ScopedCapture&) = delete;
  ScopedCapture& operator=(const ScopedCapture&) = delete;
};

// ros::Time holds unsigned 32-bit seconds: stamps before 1970 or after 2106 do not fit.
bool to_ros_time(std::int64_t stamp_ns, ros::Time& out, std::string* error) {
  constexpr std::int64_t kMaxNs =
      static_cast<std::int64_t>(std::numeric_limits<std::uint32_t>::max()) * 1000000000LL;
  if (stamp_ns < 0 || stamp_ns > kMaxNs) {
    if (error) *error = "stamp " + std::to_string(stamp_ns) + " ns is outside ROS 1 time";
    return false;
  }
  out.fromNSec(static_cast<std::uint64_t>(stamp_ns));
  return true;
}

geometry_msgs::TransformStamped to_ros(const TransformStamped& t, const ros::Time& stamp) {
  geometry_msgs::TransformStamped msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = t.header.frame_id;
  msg.child_frame_id = t.child_frame_id;
  msg.transform.translation.x = t.transform.translation.x;
  msg.transform.translation.y = t.transform.translation.y;
  msg.transform.translation.z = t.transform.translation.z;
  msg.transform.rotation.x = t.transform.rotation.x;
  msg.transform.rotation.y = t.transform.rotation.y;
  msg.transform.rotation.z = t.transform.rotation.z;
  msg.transform.rotation.w = t.transform.rotation.w;
  return msg;
}

Eigen::Isometry3d to_eigen(const geometry_msgs::Transform& t) {
  const Eigen::Quaterniond q(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.normalized().toRotationMatrix();
  pose.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
  return pose;
}

}  // namespace

struct TransformTree::Impl {
  explicit Impl(double cache_seconds) : buffer(ros::Duration(cache_seconds)) {}
  tf2::BufferCore buffer;
};

TransformTree::TransformTree(double cache_seconds) : impl_(std::make_unique<Impl>(cache_seconds)) {
  install_capture_handler();
}

TransformTree::~TransformTree() = default;

bool TransformTree::add(const TransformStamped& transform, bool is_static, std::string* error) {
  ros::Time stamp;
  std::string reason;
  if (!to_ros_time(transform.header.stamp_ns, stamp, &reason)) {
    if (error)
      *error = transform.header.frame_id + " -> " + transform.child_frame_id + ": " + reason;
    return false;
  }
  bool ok = false;
  try {
    const ScopedCapture capture(&reason);
    ok = impl_->buffer.setTransform(to_ros(transform, stamp), "bag", is_static);
  } catch (const std::exception& e) {
    reason = e.what();
    ok = false;
  }
  if (!ok && error) {
    if (reason.empty()) reason = "tf2 refused the transform";
    *error = transform.header.frame_id + " -> " + transform.child_frame_id + ": " + reason;
  }
  return ok;
}

std::optional<Eigen::Isometry3d> TransformTree::lookup(const std::string& target,
                                                       const std::string& source,
                                                       std::int64_t stamp_ns,
                                                       std::string* error) const {
  ros::Time stamp;
  std::string reason;
  if (!to_ros_time(stamp_ns, stamp, &reason)) {
    if (error) *error = "lookup " + source + " in " + target + ": " + reason;
    return std::nullopt;
  }
  try {
    const geometry_msgs::TransformStamped t = impl_->buffer.lookupTransform(target, source, stamp);
    return to_eigen(t.transform);
  } catch (const tf2::TransformException& e) {
    // Lookup (unknown frame, or a loop), Connectivity, Extrapolation, InvalidArgument.
    reason = e.what();
  } catch (const std::exception& e) {
    reason = e.what();
  }
  if (error) *error = "lookup " + source + " in " + target + ": " + reason;
  return std::nullopt;
}

bool TransformTree::has_frame(const std::string& frame) const {
  return impl_->buffer._frameExists(frame);
}

}  // namespace ctxmap::bag
