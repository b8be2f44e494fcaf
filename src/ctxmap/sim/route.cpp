#include "ctxmap/sim/route.hpp"

#include <algorithm>
#include <cmath>

namespace ctxmap::sim {

Route::Route(const RouteSpec& spec) {
  if (spec.waypoints.empty()) return;
  last_ = {spec.waypoints[0].x, spec.waypoints[0].y, core::normalize_angle(spec.start_yaw)};
  segments_.push_back({0, 0, last_, last_});
  auto turn_to = [&](double yaw) {
    const double d = core::normalize_angle(yaw - last_.theta);
    if (std::abs(d) > 1e-9)
      add({last_.x, last_.y, core::normalize_angle(yaw)}, std::abs(d) / spec.turn_rate);
  };
  for (std::size_t i = 0; i < spec.waypoints.size(); ++i) {
    const WaypointSpec& w = spec.waypoints[i];
    const double dx = w.x - last_.x, dy = w.y - last_.y, dist = std::hypot(dx, dy);
    if (dist > 1e-9) {
      turn_to(std::atan2(dy, dx));
      add({w.x, w.y, last_.theta}, dist / spec.speed);
      length_ += dist;
    }
    if (w.has_yaw) turn_to(w.yaw);
    if (w.pause_s > 0) add(last_, w.pause_s);
  }
}

void Route::add(const core::Pose2& to, double duration) {
  const double t0 = segments_.back().t1;
  segments_.push_back({t0, t0 + duration, last_, to});
  last_ = to;
}

core::Pose2 Route::pose_at(double t) const {
  if (segments_.empty()) return {};
  t = std::clamp(t, 0.0, duration());
  const auto it = std::lower_bound(segments_.begin(), segments_.end(), t,
                                   [](const Segment& s, double v) { return s.t1 < v; });
  const Segment& s = it == segments_.end() ? segments_.back() : *it;
  const double span = s.t1 - s.t0;
  return core::interpolate(s.from, s.to, span > 0 ? (t - s.t0) / span : 1.0);
}

}  // namespace ctxmap::sim
