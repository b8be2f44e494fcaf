#include "ctxmap/slam/occupancy_grid.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>

#include "ctxmap/core/error.hpp"
#include "ctxmap/core/rng.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/sim/occupancy_truth.hpp"
#include "ctxmap/sim/scene.hpp"
#include "ctxmap/sim/world.hpp"
#include "ctxmap/slam/input.hpp"
#include "ctxmap/slam/map_export.hpp"
#include "demo_recording.hpp"
#include "temp_dir.hpp"

namespace ctxmap::slam {
namespace {

using core::Pose2;
using core::Vec2;

core::Trajectory at_poses(const std::vector<Pose2>& poses) {
  core::Trajectory t;
  for (std::size_t i = 0; i < poses.size(); ++i) t.push_back({static_cast<int>(i), 0, poses[i]});
  return t;
}

struct Cell {
  int x, y;
};
Cell cell_of(const OccupancyGrid& g, const Vec2& p) {
  Cell c{};
  g.world_to_cell(p, c.x, c.y);
  EXPECT_TRUE(g.contains(c.x, c.y)) << p.transpose();
  return c;
}
CellState state_at(const OccupancyGrid& g, const Vec2& p) {
  const Cell c = cell_of(g, p);
  return g.state(c.x, c.y);
}

TEST(OccupancyGrid, SingleBeamMarksHitFreeAndUnknown) {
  OccupancyGridConfig cfg;
  // One observation: loosen the free threshold so one pass (p = 0.40) already reads as free.
  cfg.free_threshold = 0.45;
  cfg.margin = 1.0;
  LaserFrame f;
  f.index = 7;
  // The laser sits 0.2 m ahead of base_link; the robot stands at (1.02, 1) facing +y.
  const Vec2 origin(0.2, 0.0);
  f.add_endpoint({Vec2(2.0 + 0.21, 0.012), origin, 1, 0});  // 2 m ahead of the laser
  const std::vector<Pose2> poses{{1.02, 1.0, std::numbers::pi / 2}};
  const OccupancyGrid g = build_occupancy_grid({f}, at_poses(poses), cfg);

  // In the map: laser at (1.02, 1.2), endpoint at (1.02 - 0.012, 3.21).
  const Vec2 hit(1.02 - 0.012, 3.21);
  EXPECT_EQ(state_at(g, hit), CellState::kOccupied);
  const Cell hc = cell_of(g, hit);
  EXPECT_EQ(g.hits(hc.x, hc.y), 1);
  EXPECT_NEAR(g.probability(hc.x, hc.y), 0.7, 0.01);
  for (double y = 1.21; y < 3.14; y += 0.05)
    EXPECT_EQ(state_at(g, {1.02 - 0.012 * (y - 1.2) / 2.01, y}), CellState::kFree) << y;
  // Beyond the hit and beside the ray nothing was observed.
  for (double y : {3.3, 3.5, 4.0}) {
    EXPECT_EQ(state_at(g, {1.01, y}), CellState::kUnknown) << y;
    const Cell c = cell_of(g, {1.01, y});
    EXPECT_FALSE(g.observed(c.x, c.y));
  }
  EXPECT_EQ(state_at(g, {1.3, 2.0}), CellState::kUnknown);
  EXPECT_EQ(state_at(g, {0.7, 2.0}), CellState::kUnknown);

  const auto gm = occupied_points(g);
  ASSERT_EQ(gm.size(), 1u);
  EXPECT_NEAR(gm[0].p.x(), hit.x(), 1e-9);
  EXPECT_NEAR(gm[0].p.y(), hit.y(), 1e-9);
  EXPECT_EQ(gm[0].frame, 7);
  EXPECT_EQ(gm[0].laser, 1);
  EXPECT_EQ(gm[0].hits, 1);
  // Origin aligned to the resolution, data plus margin covered.
  EXPECT_NEAR(std::remainder(g.origin_x(), cfg.resolution), 0.0, 1e-9);
  EXPECT_LE(g.origin_y(), 1.2 - cfg.margin + 1e-9);
  EXPECT_GE(g.origin_y() + g.height() * g.resolution(), 3.21 + cfg.margin - 1e-9);
}

TEST(OccupancyGrid, LongAndNoReturnBeamsAddFreeSpaceOnly) {
  OccupancyGridConfig cfg;
  cfg.free_threshold = 0.45;
  cfg.max_range = 3.0;
  LaserFrame f;
  f.add_endpoint({Vec2(5.0, 0.0), Vec2::Zero(), 0, 0});  // beyond max_range: no hit
  f.add_endpoint({Vec2(0.012, -1.013), Vec2::Zero(), 0, 1});
  f.add_no_return(Vec2(0.0, 1.0), Vec2::Zero());
  const OccupancyGrid g = build_occupancy_grid({f}, at_poses({{}}), cfg);
  EXPECT_EQ(state_at(g, {2.9, 0.01}), CellState::kFree);
  EXPECT_EQ(state_at(g, {3.2, 0.01}), CellState::kUnknown);
  EXPECT_EQ(state_at(g, {0.01, 0.9}), CellState::kFree);  // no-return, clipped to the grid
  EXPECT_EQ(state_at(g, {0.012, -1.013}), CellState::kOccupied);
  EXPECT_EQ(occupied_points(g).size(), 1u);
}

TEST(OccupancyGrid, RejectsMismatchedPosesAndBadConfig) {
  EXPECT_THROW(build_occupancy_grid({LaserFrame{}}, {}, {}), core::Error);
  OccupancyGridConfig cfg;
  cfg.resolution = 0.0;
  try {
    build_occupancy_grid({}, {}, cfg);
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.location().field, "resolution");
  }
  cfg = {};
  cfg.free_threshold = 0.8;
  EXPECT_THROW(validate(cfg), core::Error);
}

// A 6.02 x 4.04 m room scanned with 720 beams from three poses: walls occupied, the inside free,
// the outside unknown.
TEST(OccupancyGrid, RectangleRoomFromSimulatedScans) {
  const double X = 3.01, Y = 2.02;  // inner faces at +-X, +-Y, off the cell borders
  auto cast = [&](const Vec2& o, const Vec2& d) {
    double t = 1e9;
    if (d.x() > 0) t = std::min(t, (X - o.x()) / d.x());
    if (d.x() < 0) t = std::min(t, (-X - o.x()) / d.x());
    if (d.y() > 0) t = std::min(t, (Y - o.y()) / d.y());
    if (d.y() < 0) t = std::min(t, (-Y - o.y()) / d.y());
    return o + t * d;
  };
  const std::vector<Pose2> poses{{0.5, -0.3, 0.4}, {-0.8, 0.4, 2.0}, {1.5, 0.9, -1.0}};
  const Vec2 laser(0.2, 0.05);
  std::vector<LaserFrame> frames;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    LaserFrame f;
    f.index = static_cast<int>(i);
    const Vec2 o = poses[i].apply(laser);
    for (int b = 0; b < 720; ++b) {
      const double a = b * std::numbers::pi / 360;
      const Vec2 w = cast(o, Vec2(std::cos(a), std::sin(a)));
      f.add_endpoint({poses[i].inverse().apply(w), laser, 0, b});
    }
    frames.push_back(f);
  }
  const OccupancyGrid g = build_occupancy_grid(frames, at_poses(poses), {});
  int occupied = 0, near_wall = 0, inside = 0, inside_free = 0, outside = 0, outside_unknown = 0;
  for (int cy = 0; cy < g.height(); ++cy)
    for (int cx = 0; cx < g.width(); ++cx) {
      const Vec2 c = g.cell_center(cx, cy);
      // Distance of the cell centre to the wall outline (negative inside).
      const double d = std::max(std::abs(c.x()) - X, std::abs(c.y()) - Y);
      const CellState s = g.state(cx, cy);
      if (s == CellState::kOccupied) {
        ++occupied;
        if (std::abs(d) < 1.5 * g.resolution()) ++near_wall;
      }
      if (d < -2 * g.resolution()) {
        ++inside;
        inside_free += s == CellState::kFree;
      } else if (d > 2 * g.resolution()) {
        ++outside;
        outside_unknown += s == CellState::kUnknown;
      }
    }
  EXPECT_GT(occupied, 0);
  EXPECT_EQ(near_wall, occupied);
  EXPECT_EQ(outside_unknown, outside);
  EXPECT_GE(inside_free, 0.98 * inside) << inside_free << " of " << inside;
  // Every 5 cm along the walls, the cell just behind the face is occupied.
  int wall = 0, wall_hit = 0;
  for (double t = -0.95; t <= 0.95; t += 0.01) {
    for (const Vec2& p : {Vec2(X + 0.01, t * Y), Vec2(-X - 0.01, t * Y), Vec2(t * X, Y + 0.01),
                          Vec2(t * X, -Y - 0.01)}) {
      ++wall;
      wall_hit += state_at(g, p) == CellState::kOccupied;
    }
  }
  EXPECT_GE(wall_hit, 0.98 * wall) << wall_hit << " of " << wall;
  // Each occupied cell is one GM point on the wall (in a corner cell, the mean of both walls'
  // endpoints lies slightly inside).
  const auto gm = occupied_points(g);
  EXPECT_EQ(static_cast<int>(gm.size()), occupied);
  for (const auto& p : gm)
    EXPECT_NEAR(std::max(std::abs(p.p.x()) - X, std::abs(p.p.y()) - Y), 0.0, g.resolution());
}

// Casts a ray from o along the unit direction d against a disk (centre c, radius rad) and a ring
// wall of radius ring around c; returns the nearer hit.
Vec2 cast_post_and_ring(const Vec2& o, const Vec2& d, const Vec2& c, double rad, double ring) {
  const Vec2 oc = o - c;
  const double b = oc.dot(d), q = oc.squaredNorm();
  const double disc = b * b - (q - rad * rad);
  if (disc >= 0 && -b - std::sqrt(disc) > 0) return o + (-b - std::sqrt(disc)) * d;
  return o + (-b + std::sqrt(b * b - (q - ring * ring))) * d;
}

// A 1.4 cm rod (a barrier rail, a rack's bracing seen edge-on) in the middle of one 5 cm cell,
// scanned at 1 deg beam spacing: 10 frames from 1.5 m whose beams hit it, then 40 from 6 m around
// it where one beam in five ends on the rod and the others pass 1.7 cm beside it, through its cell.
struct RodScene {
  Vec2 centre{0.025, 0.025};  // the middle of cell [0, 0.05)^2
  std::vector<LaserFrame> frames;
  core::Trajectory poses;
};
RodScene rod_scene() {
  RodScene scene;
  for (int k = 0; k < 50; ++k) {
    const double phi = 2.0 * std::numbers::pi * k / 25.0;
    const double range = k < 10 ? 1.5 : 6.0;
    const double lateral = k < 10 || k % 5 == 4 ? 0.0 : (k % 2 ? 0.017 : -0.017);
    const Vec2 pos = scene.centre + range * Vec2(std::cos(phi), std::sin(phi));
    const Pose2 pose{pos.x(), pos.y(), phi + std::numbers::pi};
    LaserFrame f;
    f.index = k;
    const double step = std::numbers::pi / 180.0;
    for (int b = -30; b <= 30; ++b) {
      const double a = pose.theta + b * step + lateral / range;
      const Vec2 w =
          cast_post_and_ring(pos, Vec2(std::cos(a), std::sin(a)), scene.centre, 0.007, 8.0);
      f.add_endpoint({pose.inverse().apply(w), Vec2::Zero(), 0, b + 30});
    }
    scene.frames.push_back(f);
    scene.poses.push_back({k, 0, pose});
  }
  return scene;
}

TEST(OccupancyGrid, ThinRodHitByAFewFramesStaysOccupied) {
  const RodScene scene = rod_scene();
  const OccupancyGrid g = build_occupancy_grid(scene.frames, scene.poses, {});
  const Cell c = cell_of(g, scene.centre);
  const int hit = g.hit_frames(c.x, c.y), passed = g.pass_frames(c.x, c.y);
  EXPECT_EQ(hit, 18);
  EXPECT_EQ(passed, 32);
  EXPECT_EQ(g.state(c.x, c.y), CellState::kOccupied);
  // Without the rule the passes would carve the rod out.
  OccupancyGridConfig log_odds_only;
  log_odds_only.keep_min_hits = 1000;
  const OccupancyGrid old = build_occupancy_grid(scene.frames, scene.poses, log_odds_only);
  EXPECT_NE(old.state(c.x, c.y), CellState::kOccupied);
  // Only the rod's cell: the rays beside it leave the cells around it free.
  int occupied_near = 0;
  for (int dy = -3; dy <= 3; ++dy)
    for (int dx = -3; dx <= 3; ++dx)
      occupied_near += g.state(c.x + dx, c.y + dy) == CellState::kOccupied;
  EXPECT_EQ(occupied_near, 1);
  EXPECT_EQ(g.state(c.x + 2, c.y), CellState::kFree);
}

TEST(OccupancyGrid, RemovedObjectIsClearedBySeeingThroughIt) {
  // A box face at x = 2.02 seen by 6 frames, then the box is gone and 80 frames see the wall at
  // x = 4.02 through where it stood: 6 of 86 frames hit the face's cells, below the 10 % that keep
  // a cell.
  std::vector<LaserFrame> frames;
  core::Trajectory poses;
  for (int k = 0; k < 86; ++k) {
    const double face = k < 6 ? 2.02 : 4.02;
    const Pose2 pose{0.0, 0.1 * std::sin(k), 0.05 * std::cos(k)};
    LaserFrame f;
    f.index = k;
    for (int b = -40; b <= 40; ++b) {
      const double a = pose.theta + b * 0.005;
      const Vec2 d(std::cos(a), std::sin(a));
      const Vec2 w = pose.translation() + (face - pose.x) / d.x() * d;
      f.add_endpoint({pose.inverse().apply(w), Vec2::Zero(), 0, b + 40});
    }
    frames.push_back(f);
    poses.push_back({k, 0, pose});
  }
  const std::vector<LaserFrame> early(frames.begin(), frames.begin() + 6);
  const core::Trajectory early_poses(poses.begin(), poses.begin() + 6);
  const OccupancyGrid before = build_occupancy_grid(early, early_poses, {});
  const OccupancyGrid after = build_occupancy_grid(frames, poses, {});
  int was = 0, still = 0, freed = 0;
  for (double y = -0.045; y < 0.05; y += 0.01) {  // the two cells around y = 0
    was += state_at(before, {2.03, y}) == CellState::kOccupied;
    still += state_at(after, {2.03, y}) == CellState::kOccupied;
    freed += state_at(after, {2.03, y}) == CellState::kFree;
    EXPECT_EQ(state_at(after, {4.03, y}), CellState::kOccupied) << y;
  }
  EXPECT_EQ(was, 10);
  EXPECT_EQ(still, 0);
  EXPECT_EQ(freed, 10);
}

TEST(OccupancyGrid, NoisyScansOfAWallDoNotThickenIt) {
  // A wall face at y = 1.02 scanned from 40 poses along it with 1 cm range noise and centimetre
  // pose errors (what SLAM leaves): the rule keeps no cell in front of the face that the log-odds
  // alone would not.
  core::Rng rng(5);
  std::vector<LaserFrame> frames;
  core::Trajectory poses, noisy;
  for (int k = 0; k < 40; ++k) {
    const Pose2 pose{0.1 * k, -0.5 - 0.02 * (k % 7), 0.3 * std::sin(0.7 * k)};
    LaserFrame f;
    f.index = k;
    for (int b = -60; b <= 60; ++b) {
      const double a = pose.theta + std::numbers::pi / 2 + b * 0.01;
      const Vec2 d(std::cos(a), std::sin(a));
      const double t = (1.02 - pose.y) / d.y() + 0.01 * rng.normal();
      f.add_endpoint({pose.inverse().apply(pose.translation() + t * d), Vec2::Zero(), 0, b});
    }
    frames.push_back(f);
    poses.push_back({k, 0, pose});
    noisy.push_back({k,
                     0,
                     {pose.x + 0.01 * rng.normal(), pose.y + 0.01 * rng.normal(),
                      pose.theta + 0.002 * rng.normal()}});
  }
  OccupancyGridConfig log_odds_only;
  log_odds_only.keep_min_hits = 1000;
  const OccupancyGrid g = build_occupancy_grid(frames, noisy, {});
  const OccupancyGrid old = build_occupancy_grid(frames, noisy, log_odds_only);
  int in_front = 0, in_front_old = 0, face = 0, face_cells = 0;
  for (int cy = 0; cy < g.height(); ++cy)
    for (int cx = 0; cx < g.width(); ++cx) {
      const Vec2 c = g.cell_center(cx, cy);
      if (c.x() < 0.5 || c.x() > 3.5) continue;
      // More than one cell in front of the face.
      if (c.y() < 1.02 - 1.5 * g.resolution()) {
        in_front += g.state(cx, cy) == CellState::kOccupied;
        in_front_old += old.state(cx, cy) == CellState::kOccupied;
      }
      if (std::abs(c.y() - 1.025) < 0.01) {
        ++face_cells;
        face += g.state(cx, cy) == CellState::kOccupied;
      }
    }
  EXPECT_EQ(in_front, 0);
  EXPECT_EQ(in_front_old, 0);
  EXPECT_EQ(face, face_cells);
  EXPECT_GT(face_cells, 50);
}

TEST(OccupancyGrid, GmPointsCsvRoundTrip) {
  const std::vector<GmPoint> pts{{Vec2(1.5, -2.25), 3, 0, 4}, {Vec2(0.1, 1e-3), 10, 1, 1}};
  const ctxmap::testing::TempDir tmp("gm");
  write_gm_points(tmp / "gm.csv", pts);
  const auto back = read_gm_points(tmp / "gm.csv");
  ASSERT_EQ(back.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(back[i].p, pts[i].p);
    EXPECT_EQ(back[i].frame, pts[i].frame);
    EXPECT_EQ(back[i].laser, pts[i].laser);
    EXPECT_EQ(back[i].hits, pts[i].hits);
  }
}

// The demo hall mapped with ground-truth poses must match the simulator's geometry: a
// measurable check of the whole chain (scan decoding, extrinsics, ray tracing, cell indexing).
TEST(OccupancyGrid, DemoHallWithTruePosesMatchesTrueOccupancy) {
  const io::Recording rec = io::Recording::open(ctxmap::testing::demo_recording());
  ASSERT_TRUE(rec.ground_truth() && !rec.ground_truth()->poses.empty());
  const std::vector<LaserFrame> frames = frames_from_recording(rec);
  std::map<int, std::size_t> row_of;
  for (std::size_t i = 0; i < rec.frames().size(); ++i) row_of[rec.frames()[i].index] = i;
  core::Trajectory poses;
  std::size_t beams = 0;
  for (const auto& f : frames) {
    poses.push_back({f.index, f.stamp_ns, rec.ground_truth()->poses.at(row_of.at(f.index))});
    beams += f.endpoints().size() + f.no_return().size();
  }
  const OccupancyGridConfig cfg;
  const auto t0 = std::chrono::steady_clock::now();
  const OccupancyGrid g = build_occupancy_grid(frames, poses, cfg);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("build_occupancy_grid: %zu frames, %zu beams, %d x %d cells, %.1f ms\n",
              frames.size(), beams, g.width(), g.height(), ms);

  double z_lo = 1e9, z_hi = -1e9;
  for (const auto& l : rec.calibration().lasers) {
    z_lo = std::min(z_lo, l.extrinsics.z);
    z_hi = std::max(z_hi, l.extrinsics.z);
  }
  const sim::World world(sim::load_scene(ctxmap::testing::demo_scene_path()));
  const cv::Mat truth = sim::true_occupancy(world, z_lo, z_hi, g.origin_x(), g.origin_y(),
                                            g.resolution(), g.width(), g.height());
  auto truth_near = [&](int cx, int cy) {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (g.contains(cx + dx, cy + dy) && truth.at<std::uint8_t>(cy + dy, cx + dx)) return true;
    return false;
  };
  auto map_occupied_near = [&](int cx, int cy) {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (g.contains(cx + dx, cy + dy) && g.state(cx + dx, cy + dy) == CellState::kOccupied)
          return true;
    return false;
  };
  int occupied = 0, occupied_ok = 0, surface = 0, surface_ok = 0;
  for (int cy = 0; cy < g.height(); ++cy)
    for (int cx = 0; cx < g.width(); ++cx) {
      if (g.state(cx, cy) == CellState::kOccupied) {
        ++occupied;
        occupied_ok += truth_near(cx, cy);
      }
      if (!truth.at<std::uint8_t>(cy, cx)) continue;
      // A true surface the laser saw: a solid cell facing a cell that is empty in truth and that
      // the map observed as free.
      bool faces_free = false;
      for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int nx = cx + dx, ny = cy + dy;
        faces_free |= g.contains(nx, ny) && !truth.at<std::uint8_t>(ny, nx) &&
                      g.state(nx, ny) == CellState::kFree;
      }
      if (!faces_free) continue;
      ++surface;
      surface_ok += map_occupied_near(cx, cy);
    }
  const double precision = double(occupied_ok) / std::max(occupied, 1);
  const double recall = double(surface_ok) / std::max(surface, 1);
  std::printf("occupied map cells within 1 cell of truth: %d / %d = %.3f\n", occupied_ok, occupied,
              precision);
  std::printf("seen true surface cells with a map hit within 1 cell: %d / %d = %.3f\n", surface_ok,
              surface, recall);
  EXPECT_GT(occupied, 1000);
  EXPECT_GT(surface, 1000);
  EXPECT_GE(precision, 0.90);
  EXPECT_GE(recall, 0.80);
  // The hall's walls (0..20 x 0..15 m) bound the map.
  EXPECT_LE(g.origin_x(), -0.3);
  EXPECT_GE(g.origin_x() + g.width() * g.resolution(), 20.3);
}

}  // namespace
}  // namespace ctxmap::slam

namespace ctxmap::slam {
namespace {

// A rail at 0.28 m seen by the high laser in 5 frames, then 75 frames of the low laser at 0.11 m
// passing under it to the wall behind: the low plane's passes say nothing about the rail, so the
// rail's cell stays occupied. With both lasers at one height the same data mean the object left
// (5 of 80 frames hit it) and the cell is cleared.
OccupancyGrid rail_grid(double low_height, double high_height, Vec2& rail) {
  rail = Vec2(2.025, 0.025);  // cell centres: the beams run along one row of cells
  std::vector<LaserFrame> frames;
  core::Trajectory poses;
  for (int k = 0; k < 80; ++k) {
    const Pose2 pose{0.0, 0.025, 0.0};
    const bool high = k < 5;
    LaserFrame f;
    f.index = k;
    const Vec2 end = high ? rail : Vec2(4.025, 0.025);
    f.add_endpoint({pose.inverse().apply(end), Vec2::Zero(), high ? 1 : 0, 0});
    std::const_pointer_cast<BeamGeometry>(f.scans.back().geometry)
        ->set_height(high ? high_height : low_height);
    frames.push_back(f);
    poses.push_back({k, 0, pose});
  }
  return build_occupancy_grid(frames, poses, {});
}

TEST(OccupancyGrid, ScanPlanesAtOtherHeightsDoNotClearEachOther) {
  Vec2 rail;
  const OccupancyGrid apart = rail_grid(0.11, 0.28, rail);
  int cx = 0, cy = 0;
  apart.world_to_cell(rail, cx, cy);
  EXPECT_EQ(apart.planes(), 2);
  EXPECT_EQ(apart.hit_frames(cx, cy), 5);
  EXPECT_EQ(apart.pass_frames(cx, cy), 75);
  EXPECT_EQ(apart.state(cx, cy), CellState::kOccupied);

  const OccupancyGrid together = rail_grid(0.12, 0.13, rail);
  EXPECT_EQ(together.planes(), 1);
  EXPECT_NE(together.state(cx, cy), CellState::kOccupied);
}

}  // namespace
}  // namespace ctxmap::slam
