#pragma once
// Rigid transforms. Conventions (REP-103/REP-105): x forward, y left, z up, angles in radians,
// roll/pitch/yaw applied as R = Rz(yaw) * Ry(pitch) * Rx(roll).

#include <Eigen/Geometry>
#include <cmath>

namespace ctxmap::core {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Iso3 = Eigen::Isometry3d;

// Wraps an angle to (-pi, pi].
double normalize_angle(double a);

// A planar pose (SE(2)): the pose of a child frame in a parent frame.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  // this * other: other expressed in this pose's parent frame.
  Pose2 operator*(const Pose2& other) const;
  Pose2 inverse() const;
  Vec2 apply(const Vec2& p) const;  // maps a point from the child to the parent frame
  Vec2 translation() const { return {x, y}; }
  Iso3 to_iso3() const;
  bool operator==(const Pose2&) const = default;
};

// this^-1 * b: the motion from a to b expressed in a's frame (odometry increment).
Pose2 relative(const Pose2& a, const Pose2& b);
// Linear interpolation of translation and shortest-arc interpolation of heading, t in [0, 1].
Pose2 interpolate(const Pose2& a, const Pose2& b, double t);
// Projects a 3D transform onto the plane (x, y, yaw).
Pose2 to_pose2(const Iso3& t);

// A 6-DoF pose as the six numbers a user writes in a calibration file.
struct XyzRpy {
  double x = 0.0, y = 0.0, z = 0.0;
  double roll = 0.0, pitch = 0.0, yaw = 0.0;

  Iso3 to_iso3() const;
  static XyzRpy from_iso3(const Iso3& t);
  bool operator==(const XyzRpy&) const = default;
};

Eigen::Matrix3d rotation_rpy(double roll, double pitch, double yaw);

}  // namespace ctxmap::core
