#include "ctxmap/slam/scan_matcher.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ctxmap::slam {
namespace {

// An L-shaped room corner plus a pillar: enough structure to fix x, y and heading.
std::vector<core::Vec2> room_points() {
  std::vector<core::Vec2> pts;
  for (double x = -4; x <= 4; x += 0.05) pts.emplace_back(x, 3.0);
  for (double y = -3; y <= 3; y += 0.05) pts.emplace_back(4.0, y);
  for (double a = 0; a < 2 * M_PI; a += 0.2)
    pts.emplace_back(-1.0 + 0.3 * std::cos(a), -1.0 + 0.3 * std::sin(a));
  return pts;
}

TEST(ScanMatcher, RecoversAKnownOffsetFromTheMap) {
  const std::vector<core::Vec2> world = room_points();
  LikelihoodField fine(0.05, 0.05), coarse(0.2, 0.15);
  fine.insert(world);
  coarse.insert(world);
  // The robot is truly at (0.5, 0.2, 0.1); express the map points in its frame as its scan.
  const core::Pose2 truth{0.5, 0.2, 0.1};
  std::vector<core::Vec2> scan;
  for (const auto& p : world) scan.push_back(truth.inverse().apply(p));
  for (const core::Pose2& guess : {truth, core::Pose2{0.6, 0.1, 0.15}, core::Pose2{0.4, 0.3, 0.0},
                                   core::Pose2{0.5, 0.2, 0.2}}) {
    const MatchResult r = match_scan(coarse, fine, scan, {guess}, MatchOptions{});
    EXPECT_TRUE(r.accepted);
    // Sub-cell accuracy: the field's optimum is flat to a fraction of its 5 cm cells.
    EXPECT_NEAR(r.pose.x, truth.x, 0.015);
    EXPECT_NEAR(r.pose.y, truth.y, 0.015);
    EXPECT_NEAR(r.pose.theta, truth.theta, 0.01);
    // Bilinear interpolation between cell centres caps the value at points off the centres.
    EXPECT_GT(r.score, 0.75);
  }
}

TEST(ScanMatcher, RejectsAScanThatFitsNothing) {
  LikelihoodField fine(0.05, 0.05), coarse(0.2, 0.15);
  const std::vector<core::Vec2> world = room_points();
  fine.insert(world);
  coarse.insert(world);
  std::vector<core::Vec2> elsewhere;
  for (double x = 20; x < 22; x += 0.05) elsewhere.emplace_back(x, 20.0);
  const core::Pose2 guess{0.1, 0.1, 0.0};
  const MatchResult r = match_scan(coarse, fine, elsewhere, {guess}, MatchOptions{});
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.pose, guess);
}

TEST(ScanMatcher, LikelihoodPrefersTheTruePose) {
  LikelihoodField fine(0.05, 0.05);
  const std::vector<core::Vec2> world = room_points();
  fine.insert(world);
  const double at_truth = log_likelihood(fine, 0.05, 0.075, world, core::Pose2{});
  const double shifted = log_likelihood(fine, 0.05, 0.075, world, core::Pose2{0.05, 0, 0});
  EXPECT_GT(at_truth, shifted);
  // Per point: a fraction of the -d^2/(2 sigma^2) of a 5 cm miss (-0.22) at 7.5 cm sigma.
  EXPECT_GT(at_truth / world.size(), -0.15);
  EXPECT_LT(shifted / world.size(), at_truth / world.size() - 0.05);
}

}  // namespace
}  // namespace ctxmap::slam
