#pragma once
// The robot's frame tree from /tf_static and /tf, through tf2's BufferCore (libtf2-dev): chained
// lookups through intermediate frames, interpolation in time, loop and disconnection errors.
// C++17 header (no ctxmap core includes): its implementation includes tf2 and compiles as C++17.
// The Eigen::Isometry3d results are core::Iso3.
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "ctxmap/bag/ros_messages.hpp"

namespace ctxmap::bag {

class TransformTree {
 public:
  // cache_seconds: how much /tf history is kept (tf2's cache time).
  explicit TransformTree(double cache_seconds = 1e6);
  ~TransformTree();
  TransformTree(const TransformTree&) = delete;
  TransformTree& operator=(const TransformTree&) = delete;

  // Adds one transform; false with *error set (tf2's message: a frame its own parent, a NaN
  // quaternion) when tf2 refuses it.
  bool add(const TransformStamped& transform, bool is_static, std::string* error = nullptr);
  // The pose of `source` in `target` at stamp_ns (0 = latest). Empty with *error set when the
  // frames are not connected, the stamp is outside the buffered history, or the tree has a loop.
  std::optional<Eigen::Isometry3d> lookup(const std::string& target, const std::string& source,
                                          std::int64_t stamp_ns,
                                          std::string* error = nullptr) const;
  bool has_frame(const std::string& frame) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ctxmap::bag
