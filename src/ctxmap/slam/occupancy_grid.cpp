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

void OccupancyGrid::set_keep_rule(int min_hits, double hit_fraction, int planes) {
  keep_min_hits_ = min_hits;
  keep_hit_fraction_ = hit_fraction;
  planes_ = std::max(planes, 1);
  const std::size_t n = log_odds_.size() * static_cast<std::size_t>(planes_);
  hit_frames_.assign(n, 0);
  pass_frames_.assign(n, 0);
}

void OccupancyGrid::count_observation(std::size_t cell, bool hit, int plane) {
  const std::size_t k = cell * static_cast<std::size_t>(planes_) + static_cast<std::size_t>(plane);
  std::uint16_t& n = hit ? hit_frames_[k] : pass_frames_[k];
  if (n == std::numeric_limits<std::uint16_t>::max()) {
    hit_frames_[k] /= 2;
    pass_frames_[k] /= 2;
  }
  ++n;
}

int OccupancyGrid::hit_frames(int cx, int cy) const {
  const std::size_t k = index(cx, cy) * static_cast<std::size_t>(planes_);
  int n = 0;
  for (int p = 0; p < planes_; ++p) n += hit_frames_[k + p];
  return n;
}

int OccupancyGrid::pass_frames(int cx, int cy) const {
  const std::size_t k = index(cx, cy) * static_cast<std::size_t>(planes_);
  int n = 0;
  for (int p = 0; p < planes_; ++p) n += pass_frames_[k + p];
  return n;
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
  if (keep_min_hits_ > 0)
    for (int plane = 0; plane < planes_; ++plane) {
      const std::size_t k = i * static_cast<std::size_t>(planes_) + plane;
      const int h = hit_frames_[k];
      if (h >= keep_min_hits_ && h >= keep_hit_fraction_ * (h + pass_frames_[k]))
        return CellState::kOccupied;
    }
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
  GridBuilder(OccupancyGrid& grid, const OccupancyGridConfig& cfg, std::vector<int> plane_of_laser)
      : plane_of_laser_(std::move(plane_of_laser)),
        grid_(grid),
        cfg_(cfg),
        stamp_(grid.log_odds_data().size(), -1),
        count_frame_(grid.log_odds_data().size(), -1),
        count_mask_(grid.log_odds_data().size(), 0),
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
      count(c, s, plane_of(e.laser), true);
      if (stamp_[c] == s) continue;
      stamp_[c] = s;
      lo[c] = std::min(lo[c] + static_cast<float>(cfg_.log_odds_hit),
                       static_cast<float>(cfg_.log_odds_max));
    }
    for (const auto& e : f.endpoints()) {
      const Vec2 d = e.point - e.origin;
      const double r = d.norm();
      const Vec2 a = to_grid(t.apply(e.origin));
      const int plane = plane_of(e.laser);
      if (r * r > max_range2_) {
        free_ray(a, to_grid(t.apply(e.origin + d * (cfg_.max_range / r))), true, s, plane, false);
        continue;
      }
      const Vec2 b = to_grid(t.apply(e.point));
      if (r <= cfg_.clear_guard) {
        free_ray(a, b, false, s, plane, true);
        continue;
      }
      // Up to the guard every passed cell is cleared; within it only cells no beam ended in, so
      // the free space in front of a surface is free and its own cells are kept.
      const Vec2 g = to_grid(t.apply(e.origin + d * (1.0 - cfg_.clear_guard / r)));
      free_ray(a, g, false, s, plane, false);
      free_ray(g, b, false, s, plane, true);
    }
    // Per scan rather than through no_return(): the plane is the scan's laser.
    for (const LaserScanRanges& scan : f.scans) {
      const BeamGeometry& geometry = *scan.geometry;
      const int plane = plane_of(geometry.laser());
      const Vec2 a = to_grid(t.apply(geometry.origin()));
      for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
        if (!(std::isinf(scan.ranges[i]) && scan.ranges[i] > 0.0f)) continue;
        const Vec2 dir = geometry.direction(i).normalized();
        const Vec2 b = to_grid(t.apply(geometry.origin()) + t.rotate(dir) * cfg_.max_range);
        free_ray(a, b, true, s, plane, false);
      }
    }
  }

  // Scan planes: lasers whose scan heights differ by less than kSamePlane share one (they cut
  // the same cross-section of an object, so one's passes are evidence against the other's hits);
  // the others get one each, up to kMaxPlanes. Returns the plane of each laser index.
  static std::vector<int> planes_of(const std::vector<LaserFrame>& frames) {
    std::vector<double> height;  // per laser index; NaN: not seen
    for (const auto& f : frames)
      for (const auto& scan : f.scans) {
        const auto laser = static_cast<std::size_t>(std::max(scan.geometry->laser(), 0));
        if (laser >= height.size()) height.resize(laser + 1, std::nan(""));
        height[laser] = scan.geometry->height();
      }
    std::vector<int> plane(std::max<std::size_t>(height.size(), 1), 0);
    std::vector<double> plane_height;
    for (std::size_t l = 0; l < height.size(); ++l) {
      if (std::isnan(height[l])) continue;
      std::size_t p = 0;
      while (p < plane_height.size() && std::abs(plane_height[p] - height[l]) >= kSamePlane) ++p;
      if (p == plane_height.size()) {
        if (static_cast<int>(p) == kMaxPlanes)
          --p;
        else
          plane_height.push_back(height[l]);
      }
      plane[l] = static_cast<int>(p);
    }
    return plane;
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
  static constexpr int kMaxPlanes = 8;  // bits of count_mask_
  // [m] A 2D laser's beam is about 1 cm wide at a few metres and the objects' parts (rails,
  // boards, legs) are several cm tall, so planes closer than this see the same parts.
  static constexpr double kSamePlane = 0.03;
  int plane_of(int laser) const {
    const auto l = static_cast<std::size_t>(std::max(laser, 0));
    return l < plane_of_laser_.size() ? plane_of_laser_[l] : 0;
  }
  // Counts a frame's hit or pass of a cell once per scan plane, hits first.
  void count(std::size_t c, std::int32_t s, int plane, bool hit) {
    if (count_frame_[c] != s) {
      count_frame_[c] = s;
      count_mask_[c] = 0;
    }
    const auto bit = static_cast<std::uint8_t>(1u << plane);
    if (count_mask_[c] & bit) return;
    count_mask_[c] |= bit;
    grid_.count_observation(c, hit, plane);
  }
  void free_ray(Vec2 a, Vec2 b, bool end_free, std::int32_t s, int plane, bool spare_hit_cells) {
    bool clipped = false;
    if (!clip(a, b, grid_.width(), grid_.height(), clipped)) return;
    std::vector<float>& lo = grid_.log_odds_data();
    const std::vector<std::int32_t>& hits = grid_.hits_data();
    const float miss = static_cast<float>(cfg_.log_odds_miss);
    const float lmin = static_cast<float>(cfg_.log_odds_min);
    trace(a, b, grid_.width(), end_free || clipped, [&](std::size_t c) {
      if (spare_hit_cells && hits[c] > 0) return;
      count(c, s, plane, false);
      if (stamp_[c] == s) return;
      stamp_[c] = s;
      lo[c] = std::max(lo[c] + miss, lmin);
    });
  }

  std::vector<int> plane_of_laser_;
  OccupancyGrid& grid_;
  const OccupancyGridConfig& cfg_;
  std::vector<std::int32_t> stamp_;  // frame that last updated each cell's log-odds
  // Frame of count_mask_ and the scan planes that counted the cell in it.
  std::vector<std::int32_t> count_frame_;
  std::vector<std::uint8_t> count_mask_;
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
  std::vector<int> plane_of_laser = GridBuilder::planes_of(frames);
  grid.set_keep_rule(cfg.keep_min_hits, cfg.keep_hit_fraction,
                     *std::max_element(plane_of_laser.begin(), plane_of_laser.end()) + 1);
  GridBuilder builder(grid, cfg, std::move(plane_of_laser));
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
