#pragma once
// A 2D occupancy grid in log-odds built from laser frames at known map poses, and the geometric
// map GM of the paper (one point per occupied cell) that later stages attach semantics to.
//
// Cell (cx, cy) covers [origin_x + cx * res, origin_x + (cx + 1) * res) x [origin_y + cy * res,
// ...): cy grows with y. The map_server image flips this (its row 0 is the highest y); see
// slam/map_export.hpp.

#include <cstdint>
#include <vector>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/geometry.hpp"
#include "ctxmap/core/trajectory.hpp"
#include "ctxmap/slam/laser_frames.hpp"

namespace ctxmap::slam {

struct OccupancyGridConfig {
  double resolution = 0.05;  // [m] cell size
  // Log-odds increments: hit 0.85 ~ p 0.70, miss -0.4 ~ p 0.40 (a wall needs one hit, free space
  // two passes, so a single grazing ray does not erase a wall).
  double log_odds_hit = 0.85;
  double log_odds_miss = -0.4;
  double log_odds_min = -2.0;  // clamping keeps cells able to change when the world does
  double log_odds_max = 3.5;
  // Beams longer than this trace free space up to it and mark no hit; no-return beams trace free
  // space this far.
  double max_range = 30.0;
  double margin = 1.0;               // [m] around the endpoints and laser origins
  double occupied_threshold = 0.65;  // probability at or above which a cell is occupied
  double free_threshold = 0.35;      // probability at or below which a cell is free
  // A beam spares the cells within clear_guard of its endpoint that hold an endpoint (the surface
  // it hit crosses cells at an angle there; range noise and pose errors scatter the endpoints of
  // other scans). 0 = off, the default: the hit-fraction rule below keeps those cells already, and
  // a guard keeps the range noise in front of surfaces too (docs/slam.md, "The occupancy grid").
  double clear_guard = 0.0;  // [m]
  // The clamped log-odds remember the last dozen observations of a cell only; a thin, low or
  // porous object (rack upright, pallet block, barrier rail) seen from many viewpoints is hit by
  // a share of the frames that see its cell, and passed by the others' rays. Such a cell is
  // occupied whatever the order of the observations when at least keep_min_hits frames hit it and
  // they are at least keep_hit_fraction of the frames that observed it (hit or passed); an object
  // that was removed is passed ever after, its fraction falls, and it is cleared.
  int keep_min_hits = 3;
  double keep_hit_fraction = 0.1;
};

template <class V>
void visit_fields(V& v, OccupancyGridConfig& c) {
  using core::above;
  using core::at_least;
  constexpr core::Bounds negative{.hi = 0.0, .hi_open = true};
  constexpr core::Bounds probability{.lo = 0.0, .hi = 1.0, .lo_open = true, .hi_open = true};
  v.field("resolution", c.resolution, "cell size [m]", above(0.0));
  v.field("log_odds_hit", c.log_odds_hit, "log-odds added to the cell a beam ends in", above(0.0));
  v.field("log_odds_miss", c.log_odds_miss, "log-odds added to cells a beam passes (negative)",
          negative);
  v.field("log_odds_min", c.log_odds_min, "lower clamp of a cell's log-odds", negative);
  v.field("log_odds_max", c.log_odds_max, "upper clamp of a cell's log-odds", above(0.0));
  v.field("max_range", c.max_range,
          "[m] longer beams and no-return beams add free space only, up to this range", above(0.0));
  v.field("margin", c.margin, "[m] of unknown cells around the data", at_least(0.0));
  v.field("occupied_threshold", c.occupied_threshold,
          "probability at or above which a cell is occupied", probability);
  v.field("free_threshold", c.free_threshold, "probability at or below which a cell is free",
          probability);
  v.rule("occupied_threshold", c.occupied_threshold > c.free_threshold, "must be > free_threshold");
  v.field("clear_guard", c.clear_guard,
          "[m] a beam clears no cell within this distance of its endpoint", at_least(0.0));
  v.field("keep_min_hits", c.keep_min_hits,
          "frames that must hit a cell before its hit fraction can keep it occupied", at_least(1));
  v.field("keep_hit_fraction", c.keep_hit_fraction,
          "a cell hit by at least this fraction of the frames observing it stays occupied",
          core::Bounds{.lo = 0.0, .hi = 1.0, .lo_open = true});
}

// core::validate(c): throws core::Error naming the offending field.
void validate(const OccupancyGridConfig& c);

enum class CellState : std::uint8_t { kUnknown, kFree, kOccupied };

// One point of the geometric map: an occupied cell at the mean of the endpoints that hit it.
struct GmPoint {
  core::Vec2 p = core::Vec2::Zero();  // map frame [m]
  int frame = 0;  // LaserFrame::index of the first frame whose endpoint hit the cell
  int laser = 0;  // laser of that endpoint
  int hits = 0;   // endpoints that fell into the cell over all frames
};

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  // An all-unknown grid. occupied/free thresholds are probabilities.
  OccupancyGrid(double origin_x, double origin_y, double resolution, int width, int height,
                double occupied_threshold = 0.65, double free_threshold = 0.35);
  // Enables the hit-fraction rule (OccupancyGridConfig::keep_min_hits, keep_hit_fraction) with
  // separate counts per scan plane (one per laser: lasers at different heights cut an object at
  // different heights, and the passes of one plane say nothing about the hits of another).
  void set_keep_rule(int min_hits, double hit_fraction, int planes = 1);

  double origin_x() const { return origin_x_; }
  double origin_y() const { return origin_y_; }
  double resolution() const { return resolution_; }
  int width() const { return width_; }
  int height() const { return height_; }
  double occupied_threshold() const { return occupied_threshold_; }
  double free_threshold() const { return free_threshold_; }

  bool contains(int cx, int cy) const { return cx >= 0 && cy >= 0 && cx < width_ && cy < height_; }
  std::size_t index(int cx, int cy) const {
    return static_cast<std::size_t>(cy) * static_cast<std::size_t>(width_) + cx;
  }
  // Cell containing a map point (may lie outside the grid; check contains()).
  void world_to_cell(const core::Vec2& p, int& cx, int& cy) const;
  core::Vec2 cell_center(int cx, int cy) const;

  float log_odds(int cx, int cy) const { return log_odds_[index(cx, cy)]; }
  // 0.5 for cells never observed.
  double probability(int cx, int cy) const;
  bool observed(int cx, int cy) const { return observed_[index(cx, cy)] != 0; }
  int hits(int cx, int cy) const { return hits_[index(cx, cy)]; }
  // Frames that ended a beam in the cell, and frames whose beams only passed it, summed over the
  // scan planes (saturating per plane: both are halved together, which keeps their ratio).
  int hit_frames(int cx, int cy) const;
  int pass_frames(int cx, int cy) const;
  int planes() const { return planes_; }
  // Occupied when the log-odds reach the occupied threshold or the hit-fraction rule holds; free
  // at or below the free threshold unless the rule holds; unknown when never observed or between.
  CellState state(int cx, int cy) const;
  // One frame's observation of a cell by one scan plane for the hit-fraction rule (not the
  // log-odds).
  void count_observation(std::size_t cell, bool hit, int plane = 0);

  // Raw per-cell arrays, row-major with cy as the row (index()).
  std::vector<float>& log_odds_data() { return log_odds_; }
  std::vector<std::uint8_t>& observed_data() { return observed_; }
  const std::vector<float>& log_odds_data() const { return log_odds_; }
  const std::vector<std::int32_t>& hits_data() const { return hits_; }

  // Records one endpoint in the cell (hit count, running sum of positions, first frame/laser);
  // does not change the log-odds.
  void add_endpoint(std::size_t cell, const core::Vec2& p, int frame, int laser);
  // Mean endpoint position of a cell with hits > 0.
  core::Vec2 mean_endpoint(int cx, int cy) const;
  int first_frame(int cx, int cy) const { return first_frame_[index(cx, cy)]; }
  int first_laser(int cx, int cy) const { return first_laser_[index(cx, cy)]; }

 private:
  double origin_x_ = 0.0, origin_y_ = 0.0;
  double resolution_ = 0.05;
  int width_ = 0, height_ = 0;
  double occupied_threshold_ = 0.65, free_threshold_ = 0.35;
  std::vector<float> log_odds_;
  std::vector<std::uint8_t> observed_;
  std::vector<std::int32_t> hits_;
  std::vector<double> sum_x_, sum_y_;
  std::vector<std::int32_t> first_frame_, first_laser_;
  std::vector<std::uint16_t> hit_frames_, pass_frames_;
  int planes_ = 1;         // hit_frames_/pass_frames_ hold planes_ counts per cell
  int keep_min_hits_ = 0;  // 0: the rule is off
  double keep_hit_fraction_ = 1.0;
};

// Ray-traces every beam of frames[i] from poses[i] (map pose of base_link; same order and size as
// frames, else core::Error). The grid covers all endpoints within max_range and all laser origins
// plus the margin, aligned to multiples of the resolution; no-return beams do not enlarge it (one
// open door would otherwise add max_range in every direction) and are clipped to it. Within one
// frame each cell is updated once, hits first: rays grazing a wall do not erase the cells that
// other beams of the same scan hit; a beam clears no cell within clear_guard of its endpoint.
// Deterministic (frames are inserted in order).
OccupancyGrid build_occupancy_grid(const std::vector<LaserFrame>& frames,
                                   const core::Trajectory& poses,
                                   const OccupancyGridConfig& config);

// The GM: one point per occupied cell (state() == kOccupied with at least one hit), in row-major
// cell order.
std::vector<GmPoint> occupied_points(const OccupancyGrid& grid);

}  // namespace ctxmap::slam
