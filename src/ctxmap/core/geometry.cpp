#include "ctxmap/core/geometry.hpp"

#include <algorithm>
#include <numbers>

namespace ctxmap::core {

double normalize_angle(double a) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  a = std::fmod(a, two_pi);
  if (a <= -std::numbers::pi) a += two_pi;
  if (a > std::numbers::pi) a -= two_pi;
  return a;
}

Pose2 Pose2::operator*(const Pose2& o) const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {x + c * o.x - s * o.y, y + s * o.x + c * o.y, normalize_angle(theta + o.theta)};
}

Pose2 Pose2::inverse() const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {-c * x - s * y, s * x - c * y, normalize_angle(-theta)};
}

Vec2 Pose2::apply(const Vec2& p) const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {x + c * p.x() - s * p.y(), y + s * p.x() + c * p.y()};
}

Iso3 Pose2::to_iso3() const {
  Iso3 t = Iso3::Identity();
  t.linear() = Eigen::AngleAxisd(theta, Vec3::UnitZ()).toRotationMatrix();
  t.translation() = Vec3(x, y, 0.0);
  return t;
}

Pose2 relative(const Pose2& a, const Pose2& b) {
  return a.inverse() * b;
}

Pose2 interpolate(const Pose2& a, const Pose2& b, double t) {
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y),
          normalize_angle(a.theta + t * normalize_angle(b.theta - a.theta))};
}

Pose2 to_pose2(const Iso3& t) {
  const Vec3 x_axis = t.linear().col(0);
  return {t.translation().x(), t.translation().y(), std::atan2(x_axis.y(), x_axis.x())};
}

Eigen::Matrix3d rotation_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll, Vec3::UnitX()))
      .toRotationMatrix();
}

Iso3 XyzRpy::to_iso3() const {
  Iso3 t = Iso3::Identity();
  t.linear() = rotation_rpy(roll, pitch, yaw);
  t.translation() = Vec3(x, y, z);
  return t;
}

XyzRpy XyzRpy::from_iso3(const Iso3& t) {
  const Eigen::Matrix3d r = t.linear();
  XyzRpy out;
  out.x = t.translation().x();
  out.y = t.translation().y();
  out.z = t.translation().z();
  // ZYX Euler decomposition. atan2 keeps pitch accurate near +-90 deg, where asin loses half the
  // digits. There roll and yaw turn about nearly the same axis and r(2,1), r(2,2) are mostly
  // rounding noise (at exact gimbal lock only, roll is set to 0): yaw is taken from what is left
  // after removing roll and pitch, so that the three angles always reproduce the rotation.
  out.pitch = std::atan2(-r(2, 0), std::hypot(r(0, 0), r(1, 0)));
  out.roll = std::hypot(r(2, 1), r(2, 2)) < 1e-12 ? 0.0 : std::atan2(r(2, 1), r(2, 2));
  const Eigen::Matrix3d rz = r * rotation_rpy(out.roll, out.pitch, 0.0).transpose();
  out.yaw = std::atan2(rz(1, 0), rz(0, 0));
  // An atan2 of a tiny negative is -0: the same angle, but written "-0" in recording.yaml.
  for (double* v : {&out.x, &out.y, &out.z, &out.roll, &out.pitch, &out.yaw}) *v += 0.0;
  return out;
}

}  // namespace ctxmap::core
