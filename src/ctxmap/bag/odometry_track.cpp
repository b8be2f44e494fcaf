#include "ctxmap/bag/odometry_track.hpp"

#include <algorithm>

namespace ctxmap::bag {

void OdometryTrack::add(std::int64_t stamp_ns, const core::Pose2& pose) {
  if (!samples_.empty() && stamp_ns <= samples_.back().stamp_ns) sorted_ = false;
  samples_.push_back({stamp_ns, pose});
}

void OdometryTrack::sort() const {
  if (sorted_) return;
  std::stable_sort(samples_.begin(), samples_.end(),
                   [](const Sample& a, const Sample& b) { return a.stamp_ns < b.stamp_ns; });
  // Equal stamps: the last one given wins (a republished, corrected pose).
  std::vector<Sample> unique;
  for (const auto& s : samples_) {
    if (!unique.empty() && unique.back().stamp_ns == s.stamp_ns)
      unique.back() = s;
    else
      unique.push_back(s);
  }
  samples_ = std::move(unique);
  sorted_ = true;
}

std::int64_t OdometryTrack::first_ns() const {
  sort();
  return samples_.empty() ? 0 : samples_.front().stamp_ns;
}

std::int64_t OdometryTrack::last_ns() const {
  sort();
  return samples_.empty() ? 0 : samples_.back().stamp_ns;
}

std::optional<core::Pose2> OdometryTrack::at(std::int64_t stamp_ns,
                                             std::int64_t tolerance_ns) const {
  sort();
  if (samples_.empty()) return std::nullopt;
  if (stamp_ns <= samples_.front().stamp_ns) {
    if (samples_.front().stamp_ns - stamp_ns > tolerance_ns) return std::nullopt;
    return samples_.front().pose;
  }
  if (stamp_ns >= samples_.back().stamp_ns) {
    if (stamp_ns - samples_.back().stamp_ns > tolerance_ns) return std::nullopt;
    return samples_.back().pose;
  }
  const auto hi = std::lower_bound(samples_.begin(), samples_.end(), stamp_ns,
                                   [](const Sample& s, std::int64_t t) { return s.stamp_ns < t; });
  if (hi->stamp_ns == stamp_ns) return hi->pose;
  const auto lo = hi - 1;
  const double t = static_cast<double>(stamp_ns - lo->stamp_ns) /
                   static_cast<double>(hi->stamp_ns - lo->stamp_ns);
  return core::interpolate(lo->pose, hi->pose, t);
}

}  // namespace ctxmap::bag
