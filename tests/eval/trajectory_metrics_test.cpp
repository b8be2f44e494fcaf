#include "ctxmap/eval/trajectory_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/carmen.hpp"
#include "ctxmap/io/poses_csv.hpp"
#include "temp_dir.hpp"

namespace ctxmap::eval {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::int64_t kSecond = 1'000'000'000;

// Poses at t = 0, 1, 2, ... s with index = i.
core::Trajectory make(const std::vector<core::Pose2>& poses) {
  core::Trajectory t;
  for (std::size_t i = 0; i < poses.size(); ++i)
    t.push_back({static_cast<int>(i), static_cast<std::int64_t>(i) * kSecond, poses[i]});
  return t;
}

core::Trajectory straight_line(int n, double heading) {
  std::vector<core::Pose2> p;
  for (int i = 0; i < n; ++i) p.push_back({static_cast<double>(i), 0.0, heading});
  return make(p);
}

// Relations between consecutive seconds, taken from the truth.
std::vector<Relation> consecutive_relations(const core::Trajectory& truth) {
  std::vector<Relation> r;
  for (std::size_t i = 0; i + 1 < truth.size(); ++i)
    r.push_back({static_cast<double>(i), static_cast<double>(i + 1),
                 core::relative(truth[i].pose, truth[i + 1].pose)});
  return r;
}

TEST(Relations, EstimateEqualToTruthScoresZero) {
  const auto truth = make({{0, 0, 0}, {1, 0, 0.3}, {1.5, 1, 1.2}, {0.5, 2, -2.9}, {-1, 1.5, 3.1}});
  const auto m = evaluate_relations(TimedTrajectory(truth), consecutive_relations(truth));
  EXPECT_EQ(m.used, 4u);
  EXPECT_EQ(m.skipped, 0u);
  EXPECT_NEAR(m.trans_mean, 0.0, 1e-12);
  EXPECT_NEAR(m.rot_mean, 0.0, 1e-12);
  EXPECT_NEAR(m.trans2_mean, 0.0, 1e-12);
}

TEST(Relations, ConstantHeadingOffsetOnAStraightLine) {
  // Truth drives along x at heading 0; the estimate has the same positions but heading 0.1 rad.
  // Its 1 m steps then look like (cos 0.1, -sin 0.1) in its own frame, so the error transform is
  // (cos 0.1 - 1, -sin 0.1, 0): translational error sqrt(2 - 2 cos 0.1) = 2 sin 0.05 = 0.09996 m
  // for every relation (std 0), rotational error 0.
  const auto truth = straight_line(11, 0.0);
  const auto estimate = straight_line(11, 0.1);
  const auto m = evaluate_relations(TimedTrajectory(estimate), consecutive_relations(truth));
  EXPECT_EQ(m.used, 10u);
  EXPECT_NEAR(m.trans_mean, 2 * std::sin(0.05), 1e-12);
  EXPECT_NEAR(m.trans_std, 0.0, 1e-12);
  EXPECT_NEAR(m.trans2_mean, 2 - 2 * std::cos(0.1), 1e-12);
  EXPECT_NEAR(m.rot_mean, 0.0, 1e-12);
}

TEST(Relations, RotationalErrorOfTurningInPlace) {
  // Truth turns 0.2 rad per second, the estimate 0.25: each 1 s relation is 0.05 rad off, no
  // translation. Across the +-pi seam the error must still be 0.05, not 2 pi - 0.05.
  std::vector<core::Pose2> t, e;
  for (int i = 0; i < 40; ++i) {
    t.push_back({0, 0, core::normalize_angle(0.2 * i)});
    e.push_back({0, 0, core::normalize_angle(0.25 * i)});
  }
  const auto m = evaluate_relations(TimedTrajectory(make(e)), consecutive_relations(make(t)));
  EXPECT_EQ(m.used, 39u);
  EXPECT_NEAR(m.rot_mean, 0.05, 1e-9);
  EXPECT_NEAR(m.rot_std, 0.0, 1e-9);
  EXPECT_NEAR(m.rot2_mean, 0.0025, 1e-9);
  EXPECT_NEAR(m.trans_mean, 0.0, 1e-12);
}

TEST(Relations, MixedErrorsGiveMeanAndPopulationStd) {
  // Two relations with translational errors 0.1 and 0.3 m: mean 0.2, std 0.1; squares 0.01 and
  // 0.09: mean 0.05, std 0.04.
  const auto est = straight_line(3, 0.0);
  const std::vector<Relation> rel = {{0, 1, {0.9, 0, 0}}, {1, 2, {1.3, 0, 0}}};
  const auto m = evaluate_relations(TimedTrajectory(est), rel);
  EXPECT_NEAR(m.trans_mean, 0.2, 1e-12);
  EXPECT_NEAR(m.trans_std, 0.1, 1e-12);
  EXPECT_NEAR(m.trans2_mean, 0.05, 1e-12);
  EXPECT_NEAR(m.trans2_std, 0.04, 1e-12);
}

TEST(Relations, InterpolatesBetweenPosesAndSkipsOutsideTheSpan) {
  const auto est = straight_line(3, 0.0);  // x = t for t in [0, 2]
  const std::vector<Relation> rel = {
      {0.5, 1.75, {1.25, 0, 0}},  // interpolated at both ends: exact
      {-0.1, 1.0, {1.1, 0, 0}},   // starts before the first pose
      {1.0, 2.5, {1.5, 0, 0}},    // ends after the last
      {2.0, 0.0, {-2, 0, 0}},     // backwards in time is fine, both ends inside
  };
  const auto m = evaluate_relations(TimedTrajectory(est), rel);
  EXPECT_EQ(m.used, 2u);
  EXPECT_EQ(m.skipped, 2u);
  EXPECT_NEAR(m.trans_mean, 0.0, 1e-12);
}

TEST(TimedTrajectory, HalfwayIsLinearInPositionAndShortestArcInHeading) {
  const TimedTrajectory t(make({{0, 0, 3.0}, {2, 4, -3.0}}));
  const auto p = t.at(0.5);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x, 1.0, 1e-12);
  EXPECT_NEAR(p->y, 2.0, 1e-12);
  // 3.0 -> -3.0 the short way passes through pi (0.283 rad), not through 0 (6 rad).
  EXPECT_NEAR(core::normalize_angle(p->theta - std::numbers::pi), 0.0, 1e-12);
  EXPECT_TRUE(t.at(0.0));
  EXPECT_TRUE(t.at(1.0));
  EXPECT_FALSE(t.at(1.000001));
  EXPECT_FALSE(t.at(-1e-6));
  EXPECT_FALSE(t.at(std::nan("")));
  EXPECT_FALSE(TimedTrajectory({}).at(0.0));
}

TEST(TimedTrajectory, SortsAndDropsDuplicateStamps) {
  core::Trajectory raw = {{0, 0, {0, 0, 0}},
                          {1, 2 * kSecond, {2, 0, 0}},
                          {2, 1 * kSecond, {1, 0, 0}},   // goes back: sorted into place
                          {3, 2 * kSecond, {2, 0, 0}},   // exact duplicate of index 1
                          {4, 2 * kSecond, {9, 9, 0}}};  // same stamp, other pose: dropped
  const TimedTrajectory t(raw);
  EXPECT_EQ(t.reordered(), 1u);
  EXPECT_EQ(t.duplicates_dropped(), 1u);
  EXPECT_EQ(t.conflicts_dropped(), 1u);
  ASSERT_EQ(t.poses().size(), 3u);
  EXPECT_EQ(t.poses()[1].index, 2);
  EXPECT_EQ(t.poses()[2].index, 1);  // the first of the stamp-2 poses in file order
  EXPECT_NEAR(t.at(1.5)->x, 1.5, 1e-12);
}

TEST(ReadRelations, AppliesTimeOffsetAndUsesYaw) {
  const ctxmap::testing::TempDir tmp("eval");
  const fs::path p = tmp / "rel.txt";
  {
    std::ofstream f(p);
    f << "# t1 t2 dx dy dz roll pitch yaw\n"
         "1000.5 1002.25 0.1 -0.2 9 9 9 0.3\n\n"
         "1001 1003 1 2 0 0 0 -0.5\n";
  }
  const auto r = read_relations(p, 1000.0);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_DOUBLE_EQ(r[0].t1, 0.5);
  EXPECT_DOUBLE_EQ(r[0].t2, 2.25);
  EXPECT_EQ(r[0].delta, (core::Pose2{0.1, -0.2, 0.3}));
  EXPECT_DOUBLE_EQ(r[1].delta.theta, -0.5);
  {
    std::ofstream f(p);
    f << "1 2 0 0 0 0 0 0\n1 2 0 zero 0 0 0 0\n";
  }
  try {
    read_relations(p);
    ADD_FAILURE() << "expected an error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.location().line, 2);
    EXPECT_EQ(e.location().field, "dy");
  }
  {
    std::ofstream f(p);
    f << "1 2 0 0 0 0 0\n";
  }
  EXPECT_THROW(read_relations(p), core::Error);
}

TEST(Ate, RotatedAndTranslatedCopyAlignsToZero) {
  const auto ref = make({{0, 0, 0}, {1, 0, 0.5}, {2, 1, 1.0}, {1.5, 3, 2.0}, {-1, 2, -2.5}});
  const core::Pose2 motion{3.0, -2.0, 0.7};
  core::Trajectory est = ref;
  for (auto& p : est) p.pose = motion * p.pose;
  const auto a = evaluate_ate(match_poses(est, ref));
  EXPECT_EQ(a.matched_by, "index");
  EXPECT_EQ(a.matched, 5u);
  EXPECT_NEAR(a.rmse, 0.0, 1e-9);
  EXPECT_NEAR(a.max, 0.0, 1e-9);
  EXPECT_NEAR(a.heading_rmse, 0.0, 1e-9);
  const core::Pose2 back = a.alignment * motion;  // the alignment undoes the motion
  EXPECT_NEAR(back.x, 0.0, 1e-9);
  EXPECT_NEAR(back.y, 0.0, 1e-9);
  EXPECT_NEAR(back.theta, 0.0, 1e-9);
}

TEST(Ate, KnownNoiseGivesKnownRmse) {
  // Reference on a cross; the estimate pushes (+-1, 0) outwards by 0.1 and (0, +-1) by 0.2. The
  // offsets have zero mean and zero torque about the centroid, so the best rigid alignment is
  // still the identity and the errors stay 0.1, 0.1, 0.2, 0.2: rmse sqrt(0.025) = 0.158114,
  // mean = median = 0.15, max 0.2. Moving the whole estimate rigidly must not change that.
  const auto ref = make({{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}});
  auto est = make({{1.1, 0, 0.1}, {-1.1, 0, -0.1}, {0, 1.2, 0}, {0, -1.2, 0}});
  for (auto& p : est) p.pose = core::Pose2{-4, 7, 2.0} * p.pose;
  const auto a = evaluate_ate(match_poses(est, ref));
  EXPECT_NEAR(a.rmse, std::sqrt(0.025), 1e-9);
  EXPECT_NEAR(a.mean, 0.15, 1e-9);
  EXPECT_NEAR(a.median, 0.15, 1e-9);
  EXPECT_NEAR(a.max, 0.2, 1e-9);
  EXPECT_NEAR(a.heading_rmse, std::sqrt(0.02 / 4), 1e-9);  // 0.1, -0.1, 0, 0 rad
}

TEST(Ate, MatchesByTimeWhenIndicesDiffer) {
  // The estimate has poses every 0.5 s with other indices; the reference at whole seconds.
  core::Trajectory est;
  for (int i = 0; i <= 8; ++i) est.push_back({100 + i, i * kSecond / 2, {0.5 * i, 1.0, 0.0}});
  core::Trajectory ref = straight_line(6, 0.0);  // t = 0..5 s, x = t; t = 5 is past the estimate
  const auto m = match_poses(est, ref);
  EXPECT_EQ(m.matched_by, "time");
  EXPECT_EQ(m.estimate.size(), 5u);
  EXPECT_EQ(m.unmatched, 1u);
  const auto a = evaluate_ate(m);
  EXPECT_NEAR(a.rmse, 0.0, 1e-9);  // a pure offset of 1 m in y is aligned away
  EXPECT_NEAR(a.alignment.y, -1.0, 1e-9);
  EXPECT_EQ(match_poses(est, ref, Matching::kIndex).estimate.size(), 0u);
  EXPECT_THROW(evaluate_ate(match_poses(est, ref, Matching::kIndex)), core::Error);
}

TEST(Rpe, ScaleErrorOverOneMetre) {
  // Truth moves 1 m a step, the estimate 1.1 m: every 1 m reference pair is 0.1 m off.
  std::vector<core::Pose2> e;
  for (int i = 0; i < 10; ++i) e.push_back({1.1 * i, 0, 0});
  const auto m = match_poses(make(e), straight_line(10, 0.0));
  const auto r = evaluate_rpe(m);
  EXPECT_EQ(r.pairs, 9u);
  EXPECT_EQ(r.delta, "1 m");
  EXPECT_NEAR(r.trans_rmse, 0.1, 1e-9);
  EXPECT_NEAR(r.rot_rmse, 0.0, 1e-12);
  const auto r3 = evaluate_rpe(m, {.delta_m = 1.0, .delta_frames = 3});
  EXPECT_EQ(r3.pairs, 7u);
  EXPECT_NEAR(r3.trans_rmse, 0.3, 1e-9);
  const auto r25 = evaluate_rpe(m, {.delta_m = 2.5});  // the first pose at least 2.5 m on: 3 m
  EXPECT_EQ(r25.pairs, 7u);
  EXPECT_NEAR(r25.trans_rmse, 0.3, 1e-9);
}

TEST(Report, TextAndJson) {
  const auto truth = straight_line(11, 0.0);
  const auto ev = evaluate_trajectory(straight_line(11, 0.1), truth, consecutive_relations(truth));
  ASSERT_TRUE(ev.relations && ev.ate && ev.rpe);
  const std::string text = to_text(ev);
  EXPECT_NE(text.find("relations: 10 used, 0 skipped"), std::string::npos) << text;
  EXPECT_NE(text.find("ATE: 11 poses matched by index"), std::string::npos) << text;
  EXPECT_NE(text.find("RPE over 1 m"), std::string::npos) << text;
  const auto j = nlohmann::json::parse(to_json(ev));
  EXPECT_NEAR(j["relations"]["trans_mean_m"].get<double>(), 2 * std::sin(0.05), 1e-12);
  EXPECT_EQ(j["relations"]["used"].get<int>(), 10);
  EXPECT_NEAR(j["ate"]["heading_rmse_rad"].get<double>(), 0.1, 1e-12);
  EXPECT_EQ(j["ate"]["matched_by"], "index");
  EXPECT_TRUE(j["notes"].is_array());
}

TEST(Report, NoRelationInsideTheSpanIsAnError) {
  const std::vector<Relation> far = {{100, 101, {1, 0, 0}}};
  EXPECT_THROW(evaluate_trajectory(straight_line(3, 0.0), std::nullopt, far), core::Error);
}

// The published floor of the Intel log (../shared/data/README.md): the reference poses, scored by
// interpolation at the relation times, get ~0.126 m / 4.3 deg.
constexpr double kIntelTimeOffset = 976052857.3977;

fs::path intel(const std::string& name) {
  return fs::path(CTXMAP_SHARED_DATA_DIR) / "slam/intel" / name;
}

TEST(RealData, IntelReferenceAgainstRelations) {
  if (!fs::exists(intel("intel.relations")) || !fs::exists(intel("intel-reference.poses")))
    GTEST_SKIP() << "real data not found under " << CTXMAP_SHARED_DATA_DIR;
  const auto relations = read_relations(intel("intel.relations"), kIntelTimeOffset);
  const auto reference = io::read_trajectory(intel("intel-reference.poses"));
  const TimedTrajectory timed(reference);
  EXPECT_EQ(timed.reordered(), 4u);  // the same 4 backward stamps as the log
  const auto m = evaluate_relations(timed, relations);
  EXPECT_EQ(m.used + m.skipped, relations.size());
  EXPECT_GT(m.used, 2900u);
  EXPECT_GE(m.trans_mean, 0.12);
  EXPECT_LE(m.trans_mean, 0.13);
  EXPECT_GE(m.rot_mean, 4.0 * kDeg);
  EXPECT_LE(m.rot_mean, 4.6 * kDeg);
}

TEST(RealData, IntelDeadReckoningIsMetresOff) {
  if (!fs::exists(intel("intel.relations")) || !fs::exists(intel("intel-noisy-odom.log")))
    GTEST_SKIP() << "real data not found under " << CTXMAP_SHARED_DATA_DIR;
  const auto relations = read_relations(intel("intel.relations"), kIntelTimeOffset);
  const auto odom = io::odometry_trajectory(io::read_carmen(intel("intel-noisy-odom.log")));
  const auto m = evaluate_relations(TimedTrajectory(odom), relations);
  EXPECT_GT(m.trans_mean, 1.0);
  const auto reference = io::read_trajectory(intel("intel-reference.poses"));
  const auto ate = evaluate_ate(match_poses(odom, reference));
  EXPECT_EQ(ate.matched, 910u);
  EXPECT_GT(ate.rmse, 1.0);
}

}  // namespace
}  // namespace ctxmap::eval
