#include "ctxmap/slam/occupancy_grid.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "ctxmap/core/error.hpp"

namespace ctxmap::slam {
namespace {

using core::Vec2;

// Clips the segment a-b (cell coordinates) to [0, w) x [0, h) (Liang-Barsky). Returns false when
// nothing is left; end_clipped tells whether b moved.
bool clip(Vec2& a, Vec2& b, double w, double h, bool& end_clipped) {
  // Stay a hair inside the upper borders so floor() never yields w or h.
  const double xmax = w - 1e-9, ymax = h - 1e-9;
  const Vec2 d = b - a;
  double t0 = 0.0, t1 = 1.0;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a.x(), xmax - a.x(), a.y(), ymax - a.y()};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  end_clipped = t1 < 1.0;
  const Vec2 a0 = a;
  a = a0 + t0 * d;
  b = a0 + t1 * d;
  return true;
}

// Visits the cells a segment (cell coordinates, both ends inside the grid) passes, one per step
// along its major axis, from the start's cell up to but excluding the end's cell; the end's cell
// too when include_end. The minor coordinate is fixed point (32 fractional bits) sampled at the
// centre of each major-axis cell and clamped to the rows/columns of the two ends, which keeps it
// inside the grid without a bounds check per cell.
template <class Visit>
inline void trace(const Vec2& a, const Vec2& b, int width, bool include_end, Visit&& visit) {
  const int cx0 = static_cast<int>(a.x()), cy0 = static_cast<int>(a.y());
  const int cx1 = static_cast<int>(b.x()), cy1 = static_cast<int>(b.y());
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  constexpr double kOne = 4294967296.0;  // 2^32
  if (std::abs(dx) >= std::abs(dy)) {
    const int n = std::abs(cx1 - cx0);
    const int sx = cx1 >= cx0 ? 1 : -1;
    const double slope = dx != 0.0 ? dy / dx : 0.0;
    const int lo = std::min(cy0, cy1), hi = std::max(cy0, cy1);
    std::int64_t yf = std::llround((a.y() + (cx0 + 0.5 - a.x()) * slope) * kOne);
    const std::int64_t step = std::llround(sx * slope * kOne);
    int cx = cx0;
    for (int k = 0; k < n; ++k, cx += sx, yf += step) {
      const int cy = std::clamp(static_cast<int>(yf >> 32), lo, hi);
      visit(static_cast<std::size_t>(cy) * width + cx);
    }
    if (n == 0 && cy0 != cy1) visit(static_cast<std::size_t>(cy0) * width + cx0);
  } else {
    const int n = std::abs(cy1 - cy0);
    const int sy = cy1 >= cy0 ? 1 : -1;
    const double slope = dx / dy;
    const int lo = std::min(cx0, cx1), hi = std::max(cx0, cx1);
    std::int64_t xf = std::llround((a.x() + (cy0 + 0.5 - a.y()) * slope) * kOne);
    const std::int64_t step = std::llround(sy * slope * kOne);
    int cy = cy0;
    for (int k = 0; k < n; ++k, cy += sy, xf += step) {
      const int cx = std::clamp(static_cast<int>(xf >> 32), lo, hi);
      visit(static_cast<std::size_t>(cy) * width + cx);
    }
    if (n == 0 && cx0 != cx1) visit(static_cast<std::size_t>(cy0) * width + cx0);
  }
  if (include_end) visit(static_cast<std::size_t>(cy1) * width + cx1);
}

struct FrameTransform {
  double c, s, x, y;
  Vec2 apply(const Vec2& p) const { return {c * p.x() - s * p.y() + x, s * p.x() + c * p.y() + y}; }
  Vec2 rotate(const Vec2& d) const { return {c * d.x() - s * d.y(), s * d.x() + c * d.y()}; }
};

}  // namespace

void validate(const OccupancyGridConfig& c) {
  core::validate(c);
}

OccupancyGrid::OccupancyGrid(double origin_x, double origin_y, double resolution, int width,
                             int height, double occupied_threshold, double free_threshold)
    : origin_x_(origin_x),
      origin_y_(origin_y),
      resolution_(resolution),
      width_(width),
      height_(height),
      occupied_threshold_(occupied_threshold),
      free_threshold_(free_threshold) {
  if (!(resolution > 0.0) || width < 0 || height < 0)
    throw core::Error("invalid occupancy grid geometry");
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  log_odds_.assign(n, 0.0f);
  observed_.assign(n, 0);
  hits_.assign(n, 0);
  sum_x_.assign(n, 0.0);
  sum_y_.assign(n, 0.0);
  first_frame_.assign(n, -1);
  first_laser_.assign(n, -1);
  hit_frames_.assign(n, 0);
  pass_frames_.assign(n, 0);
}

void OccupancyGrid::set_keep_rule(int min_hits, double hit_fraction) {
  keep_min_hits_ = min_hits;
  keep_hit_fraction_ = hit_fraction;
}

void OccupancyGrid::count_observation(std::size_t cell, bool hit) {
  std::uint16_t& n = hit ? hit_frames_[cell] : pass_frames_[cell];
  if (n == std::numeric_limits<std::uint16_t>::max()) {
    hit_frames_[cell] /= 2;
    pass_frames_[cell] /= 2;
  }
  ++n;
}

void OccupancyGrid::world_to_cell(const Vec2& p, int& cx, int& cy) const {
  cx = static_cast<int>(std::floor((p.x() - origin_x_) / resolution_));
  cy = static_cast<int>(std::floor((p.y() - origin_y_) / resolution_));
}

Vec2 OccupancyGrid::cell_center(int cx, int cy) const {
  return {origin_x_ + (cx + 0.5) * resolution_, origin_y_ + (cy + 0.5) * resolution_};
}

double OccupancyGrid::probability(int cx, int cy) const {
  return 1.0 - 1.0 / (1.0 + std::exp(static_cast<double>(log_odds_[index(cx, cy)])));
}

CellState OccupancyGrid::state(int cx, int cy) const {
  const std::size_t i = index(cx, cy);
  if (!observed_[i]) return CellState::kUnknown;
  const double p = 1.0 - 1.0 / (1.0 + std::exp(static_cast<double>(log_odds_[i])));
  if (p >= occupied_threshold_) return CellState::kOccupied;
  const int h = hit_frames_[i];
  if (keep_min_hits_ > 0 && h >= keep_min_hits_ && h >= keep_hit_fraction_ * (h + pass_frames_[i]))
    return CellState::kOccupied;
  if (p <= free_threshold_) return CellState::kFree;
  return CellState::kUnknown;
}

void OccupancyGrid::add_endpoint(std::size_t cell, const Vec2& p, int frame, int laser) {
  if (hits_[cell]++ == 0) {
    first_frame_[cell] = frame;
    first_laser_[cell] = laser;
  }
  sum_x_[cell] += p.x();
  sum_y_[cell] += p.y();
}

Vec2 OccupancyGrid::mean_endpoint(int cx, int cy) const {
  const std::size_t i = index(cx, cy);
  if (hits_[i] == 0) return cell_center(cx, cy);
  return {sum_x_[i] / hits_[i], sum_y_[i] / hits_[i]};
}

namespace {

// An empty grid covering the laser origins and the endpoints truncated to max_range, with a
// margin.
OccupancyGrid covering_grid(const std::vector<LaserFrame>& frames,
                            const std::vector<FrameTransform>& tf, const OccupancyGridConfig& cfg) {
  const double max_range = cfg.max_range;
  const double max_range2 = max_range * max_range;
  Vec2 lo = Vec2::Constant(1e300), hi = Vec2::Constant(-1e300);
  auto extend = [&](const Vec2& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (std::size_t i = 0; i < frames.size(); ++i) {
    extend(tf[i].apply(Vec2::Zero()));
    for (const auto& e : frames[i].endpoints()) {
      const Vec2 d = e.point - e.origin;
      const double r2 = d.squaredNorm();
      const Vec2 end = r2 > max_range2 ? Vec2(e.origin + d * (max_range / std::sqrt(r2))) : e.point;
      extend(tf[i].apply(e.origin));
      extend(tf[i].apply(end));
    }
  }
  if (lo.x() > hi.x()) lo = hi = Vec2::Zero();
  const double res = cfg.resolution;
  // At least two cells of margin so endpoints never sit on the border.
  const double margin = std::max(cfg.margin, 2.0 * res);
  const double ox = std::floor((lo.x() - margin) / res) * res;
  const double oy = std::floor((lo.y() - margin) / res) * res;
  const double wx = std::ceil((hi.x() + margin - ox) / res);
  const double wy = std::ceil((hi.y() + margin - oy) / res);
  // Negated so that NaN (from a NaN pose) fails too; %g keeps a 1e300 from printing 301 digits.
  if (!(wx * wy <= 4e8))
    throw core::Error(
        fmt::format("occupancy grid: the data spans {:.6g} x {:.6g} m, too large for "
                    "resolution {} m (check the poses)",
                    wx * res, wy * res, res));
  return OccupancyGrid(ox, oy, res, static_cast<int>(wx), static_cast<int>(wy),
                       cfg.occupied_threshold, cfg.free_threshold);
}

}  // namespace

namespace {

// Inserts the frames into a covering grid: the log-odds with one update per cell and frame (hits
// first), the frame counts of the hit-fraction rule, and the endpoints.
class GridBuilder {
 public:
  GridBuilder(OccupancyGrid& grid, const OccupancyGridConfig& cfg)
      : grid_(grid),
        cfg_(cfg),
        stamp_(grid.log_odds_data().size(), -1),
        max_range2_(cfg.max_range * cfg.max_range) {}

  // Every endpoint first, so that the guard below knows all cells that hold one, whatever the
  // order of the frames.
  void add_endpoints(const LaserFrame& f, const FrameTransform& t) {
    for (const auto& e : f.endpoints()) {
      if ((e.point - e.origin).squaredNorm() > max_range2_) continue;
      const Vec2 p = t.apply(e.point);
      grid_.add_endpoint(cell_of(to_grid(p)), p, f.index, e.laser);
    }
  }

  void insert(const LaserFrame& f, const FrameTransform& t, std::int32_t s) {
    std::vector<float>& lo = grid_.log_odds_data();
    for (const auto& e : f.endpoints()) {
      if ((e.point - e.origin).squaredNorm() > max_range2_) continue;
      const std::size_t c = cell_of(to_grid(t.apply(e.point)));
      if (stamp_[c] == s) continue;
      stamp_[c] = s;
      lo[c] = std::min(lo[c] + static_cast<float>(cfg_.log_odds_hit),
                       static_cast<float>(cfg_.log_odds_max));
      grid_.count_observation(c, true);
    }
    for (const auto& e : f.endpoints()) {
      const Vec2 d = e.point - e.origin;
      const double r = d.norm();
      const Vec2 a = to_grid(t.apply(e.origin));
      if (r * r > max_range2_) {
        free_ray(a, to_grid(t.apply(e.origin + d * (cfg_.max_range / r))), true, s, false);
        continue;
      }
      const Vec2 b = to_grid(t.apply(e.point));
      if (r <= cfg_.clear_guard) {
        free_ray(a, b, false, s, true);
        continue;
      }
      // Up to the guard every passed cell is cleared; within it only cells no beam ended in, so
      // the free space in front of a surface is free and its own cells are kept.
      const Vec2 g = to_grid(t.apply(e.origin + d * (1.0 - cfg_.clear_guard / r)));
      free_ray(a, g, false, s, false);
      free_ray(g, b, false, s, true);
    }
    for (const auto& [dir, origin] : f.no_return()) {
      const Vec2 a = to_grid(t.apply(origin));
      const Vec2 b = to_grid(t.apply(origin) + t.rotate(dir.normalized()) * cfg_.max_range);
      free_ray(a, b, true, s, false);
    }
  }

  void finish() {
    std::vector<std::uint8_t>& observed = grid_.observed_data();
    for (std::size_t c = 0; c < stamp_.size(); ++c) observed[c] = stamp_[c] >= 0;
  }

 private:
  // Same arithmetic as world_to_cell, so a point on a cell border lands in the same cell.
  Vec2 to_grid(const Vec2& p) const {
    return {(p.x() - grid_.origin_x()) / grid_.resolution(),
            (p.y() - grid_.origin_y()) / grid_.resolution()};
  }
  std::size_t cell_of(const Vec2& g) const {
    return static_cast<std::size_t>(g.y()) * grid_.width() + static_cast<std::size_t>(g.x());
  }
  void free_ray(Vec2 a, Vec2 b, bool end_free, std::int32_t s, bool spare_hit_cells) {
    bool clipped = false;
    if (!clip(a, b, grid_.width(), grid_.height(), clipped)) return;
    std::vector<float>& lo = grid_.log_odds_data();
    const std::vector<std::int32_t>& hits = grid_.hits_data();
    const float miss = static_cast<float>(cfg_.log_odds_miss);
    const float lmin = static_cast<float>(cfg_.log_odds_min);
    trace(a, b, grid_.width(), end_free || clipped, [&](std::size_t c) {
      if (stamp_[c] == s || (spare_hit_cells && hits[c] > 0)) return;
      stamp_[c] = s;
      lo[c] = std::max(lo[c] + miss, lmin);
      grid_.count_observation(c, false);
    });
  }

  OccupancyGrid& grid_;
  const OccupancyGridConfig& cfg_;
  std::vector<std::int32_t> stamp_;  // frame that last updated each cell
  double max_range2_;
};

}  // namespace

OccupancyGrid build_occupancy_grid(const std::vector<LaserFrame>& frames,
                                   const core::Trajectory& poses, const OccupancyGridConfig& cfg) {
  validate(cfg);
  if (frames.size() != poses.size())
    throw core::Error("occupancy grid: " + std::to_string(frames.size()) + " laser frames but " +
                      std::to_string(poses.size()) + " poses");
  std::vector<FrameTransform> tf(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const core::Pose2& p = poses[i].pose;
    tf[i] = {std::cos(p.theta), std::sin(p.theta), p.x, p.y};
  }
  OccupancyGrid grid = covering_grid(frames, tf, cfg);
  grid.set_keep_rule(cfg.keep_min_hits, cfg.keep_hit_fraction);
  GridBuilder builder(grid, cfg);
  for (std::size_t i = 0; i < frames.size(); ++i) builder.add_endpoints(frames[i], tf[i]);
  for (std::size_t i = 0; i < frames.size(); ++i)
    builder.insert(frames[i], tf[i], static_cast<std::int32_t>(i));
  builder.finish();
  return grid;
}

std::vector<GmPoint> occupied_points(const OccupancyGrid& grid) {
  std::vector<GmPoint> out;
  for (int cy = 0; cy < grid.height(); ++cy)
    for (int cx = 0; cx < grid.width(); ++cx) {
      if (grid.hits(cx, cy) == 0 || grid.state(cx, cy) != CellState::kOccupied) continue;
      out.push_back({grid.mean_endpoint(cx, cy), grid.first_frame(cx, cy), grid.first_laser(cx, cy),
                     grid.hits(cx, cy)});
    }
  return out;
}

}  // namespace ctxmap::slam
