#include "ctxmap/sim/laser_simulator.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace ctxmap::sim {

using core::Vec3;

core::LaserSpec to_laser_spec(const LaserSimSpec& s) {
  core::LaserSpec l;
  l.name = s.name;
  l.extrinsics = s.pose;
  const double deg = std::numbers::pi / 180.0;
  l.angle_increment = s.resolution_deg * deg;
  const int half_beams = static_cast<int>(std::floor(0.5 * s.fov_deg / s.resolution_deg + 1e-9));
  l.angle_min = -half_beams * l.angle_increment;
  l.angle_max = half_beams * l.angle_increment;
  l.range_min = s.range_min;
  l.range_max = s.range_max;
  return l;
}

LaserSimulator::LaserSimulator(const World& world, const LaserSimSpec& spec)
    : world_(world), sim_(spec), spec_(to_laser_spec(spec)) {}

SimulatedScan LaserSimulator::scan(const core::Iso3& world_from_laser, core::Rng& rng,
                                   bool noise) const {
  const int n = spec_.beam_count();
  SimulatedScan out;
  out.ranges.resize(n);
  out.true_ranges.resize(n);
  out.ids.resize(n);

  // Candidates: primitives that cross the scan plane (z = 0 in the laser frame) within range, each
  // with the angular interval it covers; a beam is tested only against those containing its angle.
  struct Candidate {
    int index;
    double centre, lo, hi;
    bool all;
  };
  const core::Iso3 laser_from_world = world_from_laser.inverse();
  const auto& prims = world_.primitives();
  std::vector<Candidate> cands;
  for (int i = 0; i < static_cast<int>(prims.size()); ++i) {
    const Primitive& p = prims[i];
    if (p.shape == Shape::kFloor || p.shape == Shape::kCeiling) {
      cands.push_back({i, 0, 0, 0, true});
      continue;
    }
    double zmin = 1e300, zmax = -1e300, xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    std::array<Vec3, 8> local;
    const auto corners = p.corners();
    for (int k = 0; k < 8; ++k) {
      local[k] = laser_from_world * corners[k];
      zmin = std::min(zmin, local[k].z()), zmax = std::max(zmax, local[k].z());
      xmin = std::min(xmin, local[k].x()), xmax = std::max(xmax, local[k].x());
      ymin = std::min(ymin, local[k].y()), ymax = std::max(ymax, local[k].y());
    }
    if (zmin > 0 || zmax < 0) continue;
    const double dx = std::max({xmin, -xmax, 0.0}), dy = std::max({ymin, -ymax, 0.0});
    if (dx * dx + dy * dy > spec_.range_max * spec_.range_max) continue;
    if (xmin <= 0 && xmax >= 0 && ymin <= 0 && ymax >= 0) {
      cands.push_back({i, 0, 0, 0, true});
      continue;
    }
    const double centre = std::atan2(0.5 * (ymin + ymax), 0.5 * (xmin + xmax));
    double lo = 1e9, hi = -1e9;
    for (const Vec3& c : local) {
      const double d = core::normalize_angle(std::atan2(c.y(), c.x()) - centre);
      lo = std::min(lo, d), hi = std::max(hi, d);
    }
    cands.push_back({i, centre, lo - 1e-6, hi + 1e-6, false});
  }

  const Vec3 origin = world_from_laser.translation();
  const Eigen::Matrix3d rot = world_from_laser.linear();
  std::vector<int> beam_cands;
  for (int b = 0; b < n; ++b) {
    const double a = spec_.beam_angle(b);
    beam_cands.clear();
    for (const Candidate& c : cands) {
      if (c.all) {
        beam_cands.push_back(c.index);
        continue;
      }
      const double d = core::normalize_angle(a - c.centre);
      if (d >= c.lo && d <= c.hi) beam_cands.push_back(c.index);
    }
    const Vec3 dir = rot * Vec3(std::cos(a), std::sin(a), 0.0);
    const auto hit = world_.cast(origin, dir, spec_.range_max, &beam_cands);
    constexpr float kInf = std::numeric_limits<float>::infinity();
    if (!hit) {
      out.ranges[b] = out.true_ranges[b] = kInf;
      out.ids[b] = 0;
      continue;
    }
    out.true_ranges[b] = static_cast<float>(hit->t);
    out.ids[b] = static_cast<std::uint16_t>(prims[hit->primitive].instance);
    double r = hit->t;
    if (noise) {
      r += sim_.noise_std * rng.normal();
      if (rng.bernoulli(sim_.dropout_prob)) {
        out.ranges[b] = std::numeric_limits<float>::quiet_NaN();
        out.ids[b] = 0;
        continue;
      }
    }
    out.ranges[b] = r >= spec_.range_max ? kInf : static_cast<float>(r);
  }
  return out;
}

}  // namespace ctxmap::sim
