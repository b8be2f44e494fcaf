#include "ctxmap/io/poses_csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ctxmap/core/error.hpp"
#include "io_test_util.hpp"

namespace ctxmap::io {
namespace {

using test::expect_error;
using test::spit;
using test::TempDir;

TEST(PosesCsv, RoundTripIsExact) {
  TempDir dir;
  core::Trajectory t;
  // Values that a fixed-precision writer would round: the shortest round-trip text must not.
  t.push_back({0, 1'700'000'000'123'456'789LL, {0.1, -0.2, std::numbers::pi}});
  t.push_back({7, -5, {1.0 / 3.0, 1e-300, -std::numbers::pi / 7}});
  t.push_back({8, 0, {123456.789012345, -0.0, 5e-324}});
  write_poses_csv(dir / "poses.csv", t);
  EXPECT_TRUE(test::slurp(dir / "poses.csv").starts_with("index,stamp_ns,x,y,theta\n"));
  const core::Trajectory back = read_trajectory(dir / "poses.csv");
  ASSERT_EQ(back.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_EQ(back[i], t[i]) << "row " << i;
  EXPECT_TRUE(std::signbit(back[2].pose.y));
}

TEST(PosesCsv, WriteLeavesNoTemporaryFiles) {
  TempDir dir;
  write_poses_csv(dir / "poses.csv", {{0, 1, {1, 2, 3}}});
  write_poses_csv(dir / "poses.csv", {});
  EXPECT_EQ(test::tree_bytes(dir.path()).size(), 1u);
  EXPECT_TRUE(read_trajectory(dir / "poses.csv").empty());
}

TEST(PosesCsv, ReadsReferenceText) {
  TempDir dir;
  spit(dir / "ref.poses",
       "# t x y theta\n"
       "32.9068 0.600266 -0.032033 -0.354665\n"
       "\n"
       "  35.1051\t0.682310 -0.100086 -0.938803  # trailing comment\n"
       "1.13486e+09 1 2 3\n");
  const core::Trajectory t = read_trajectory(dir / "ref.poses");
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].index, 0);
  EXPECT_EQ(t[0].stamp_ns, 32'906'800'000LL);
  EXPECT_EQ(t[0].pose, (core::Pose2{0.600266, -0.032033, -0.354665}));
  EXPECT_EQ(t[1].index, 1);
  EXPECT_EQ(t[1].stamp_ns, 35'105'100'000LL);
  EXPECT_EQ(t[2].stamp_ns, 1'134'860'000'000'000'000LL);
}

TEST(PosesCsv, TextErrorsNameLineAndField) {
  TempDir dir;
  spit(dir / "a.poses", "1 2 3 4\n1.5 2 x 4\n");
  core::Error e = expect_error([&] { read_trajectory(dir / "a.poses"); });
  EXPECT_EQ(e.location().line, 2);
  EXPECT_EQ(e.location().field, "y");
  EXPECT_NE(e.message().find("'x'"), std::string::npos);

  spit(dir / "b.poses", "1 2 3 4\n\n2 3 4\n");
  e = expect_error([&] { read_trajectory(dir / "b.poses"); });
  EXPECT_EQ(e.location().line, 3);
  EXPECT_NE(e.message().find("found 3"), std::string::npos);

  spit(dir / "c.poses", "1 2 3 nan\n");
  e = expect_error([&] { read_trajectory(dir / "c.poses"); });
  EXPECT_EQ(e.location().field, "theta");
}

TEST(PosesCsv, CsvErrorsNameLineAndColumn) {
  TempDir dir;
  spit(dir / "p.csv", "index,stamp_ns,x,y,theta\n0,10,1,2,3\n1,20,1,oops,3\n");
  core::Error e = expect_error([&] { read_trajectory(dir / "p.csv"); });
  EXPECT_EQ(e.location().line, 3);
  EXPECT_EQ(e.location().field, "y");

  spit(dir / "q.csv", "index,stamp_ns,x,y,yaw\n");
  e = expect_error([&] { read_trajectory(dir / "q.csv"); });
  EXPECT_EQ(e.location().line, 1);
  EXPECT_EQ(e.location().field, "theta");
}

}  // namespace
}  // namespace ctxmap::io
