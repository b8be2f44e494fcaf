// The compact frame storage (ranges per laser, geometry shared) must give exactly the endpoints
// that transforming every beam in 3D gives, and keep explicit points as they were added.
#include "ctxmap/slam/laser_frames.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "ctxmap/io/carmen.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/sim/recorder.hpp"
#include "ctxmap/sim/scene.hpp"
#include "ctxmap/slam/input.hpp"
#include "small_scene.hpp"
#include "temp_dir.hpp"

namespace ctxmap::slam {
namespace {

using core::Vec2;

TEST(LaserFrames, RecordingEndpointsEqualTheLasersTransformBitForBit) {
  const ctxmap::testing::TempDir tmp("frames");
  sim::SimulateOptions o;
  o.out = tmp / "rec";
  sim::simulate(sim::parse_scene(ctxmap::testing::kSmallSceneYaml, "small.yaml"), o);
  const io::Recording rec = io::Recording::open(tmp / "rec");
  const auto& lasers = rec.calibration().lasers;
  ASSERT_GE(lasers.size(), 2u);
  const std::vector<LaserFrame> frames = frames_from_recording(rec);
  ASSERT_EQ(frames.size(), rec.frames().size());

  std::size_t returns = 0, no_returns = 0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    // The reference: every beam through the laser's 3D extrinsics, as a sensor driver would.
    std::vector<BeamEndpoint> expected;
    std::vector<std::pair<Vec2, Vec2>> expected_free;
    for (std::size_t l = 0; l < lasers.size(); ++l) {
      const core::Iso3 t = lasers[l].extrinsics.to_iso3();
      const Vec2 origin(t.translation().x(), t.translation().y());
      const core::Scan scan = rec.load_scan(f, l);
      for (std::size_t b = 0; b < scan.ranges.size(); ++b) {
        const float r = scan.ranges[b];
        const double a = lasers[l].beam_angle(static_cast<int>(b));
        if (lasers[l].is_valid(r)) {
          const core::Vec3 p = t * core::Vec3(r * std::cos(a), r * std::sin(a), 0);
          expected.push_back({Vec2(p.x(), p.y()), origin, int(l), int(b)});
        } else if (std::isinf(r) && r > 0) {
          const core::Vec3 d = t.linear() * core::Vec3(std::cos(a), std::sin(a), 0);
          expected_free.emplace_back(Vec2(d.x(), d.y()).normalized(), origin);
        }
      }
    }
    std::size_t i = 0;
    for (const BeamEndpoint& e : frames[f].endpoints()) {
      ASSERT_LT(i, expected.size());
      EXPECT_EQ(e.point, expected[i].point) << "frame " << f << " endpoint " << i;
      EXPECT_EQ(e.origin, expected[i].origin);
      EXPECT_EQ(e.laser, expected[i].laser);
      EXPECT_EQ(e.beam, expected[i].beam);
      ++i;
    }
    EXPECT_EQ(i, expected.size());
    std::size_t k = 0;
    for (const auto& [dir, origin] : frames[f].no_return()) {
      ASSERT_LT(k, expected_free.size());
      EXPECT_EQ(dir, expected_free[k].first);
      EXPECT_EQ(origin, expected_free[k].second);
      ++k;
    }
    EXPECT_EQ(k, expected_free.size());
    returns += i, no_returns += k;
    // One geometry per laser for the whole recording: the frames hold ranges only.
    ASSERT_EQ(frames[f].scans.size(), lasers.size());
    for (std::size_t l = 0; l < lasers.size(); ++l)
      EXPECT_EQ(frames[f].scans[l].geometry, frames[0].scans[l].geometry);
  }
  EXPECT_GT(returns, 100u);
  (void)no_returns;  // a closed 6 x 5 m hall: there may be none (the explicit test covers them)
}

TEST(LaserFrames, ExplicitPointsComeBackUnchangedAndInOrder) {
  LaserFrame f;
  const Vec2 o1(0.2, -0.1), o2(-0.3, 0.05);
  const std::vector<BeamEndpoint> in{{Vec2(1.0 / 3, -2.7), o1, 1, 5},
                                     {Vec2(-0.0, 1e-17), o1, 1, 9},
                                     {Vec2(4.1, 0.3), o2, 0, 2},
                                     {Vec2(7.3, -1.1), o1, 1, 0}};
  for (const auto& e : in) f.add_endpoint(e);
  f.add_no_return(Vec2(0.0, 2.0), o2);
  const LaserFrame copy = f;
  f.add_endpoint({Vec2(9.0, 9.0), o1, 1, 1});  // extends f only, not the copy sharing its geometry

  std::vector<BeamEndpoint> out(copy.endpoints().begin(), copy.endpoints().end());
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].point, in[i].point) << i;
    EXPECT_EQ(out[i].origin, in[i].origin) << i;
    EXPECT_EQ(out[i].laser, in[i].laser) << i;
    EXPECT_EQ(out[i].beam, in[i].beam) << i;
  }
  ASSERT_EQ(copy.no_return().size(), 1u);
  EXPECT_EQ((*copy.no_return().begin()).first, Vec2(0.0, 2.0));
  EXPECT_EQ((*copy.no_return().begin()).second, o2);
  EXPECT_EQ(f.endpoints().size(), in.size() + 1);
  EXPECT_EQ(f.beam_count(), in.size() + 2);
  EXPECT_EQ(LaserFrame{}.endpoints().size(), 0u);
}

TEST(LaserFrames, CarmenReturnsNoReturnsAndDropouts) {
  io::CarmenLog log;
  for (int i = 0; i < 3; ++i) {
    io::CarmenLaserRecord r;
    r.stamp_s = 10.0 + i;
    r.angle_min = -std::numbers::pi / 2;
    r.angle_increment = std::numbers::pi / 2;
    r.range_max = 8.0;
    r.ranges = {2.0f, 8.0f, std::numeric_limits<float>::quiet_NaN()};
    r.odom = {1.0 * i, 0.5, 0.3};
    // Laser 0.1 m ahead of the robot on the first two records, moved on the third.
    r.laser_pose = r.odom * core::Pose2{i < 2 ? 0.1 : 0.2, 0.0, 0.0};
    log.lasers.push_back(r);
  }
  const std::vector<LaserFrame> frames = frames_from_carmen(log);
  ASSERT_EQ(frames.size(), 3u);
  // The mounting differs by rounding, or really (third record): the beams are held once.
  EXPECT_EQ(frames[0].scans[0].geometry->beams(), frames[1].scans[0].geometry->beams());
  EXPECT_EQ(frames[1].scans[0].geometry->beams(), frames[2].scans[0].geometry->beams());
  for (int i = 0; i < 3; ++i) {
    const LaserFrame& f = frames[i];
    EXPECT_EQ(f.stamp_ns, 10'000'000'000LL + 1'000'000'000LL * i);
    ASSERT_EQ(f.endpoints().size(), 1u);  // 8 m is the maximum: no return; NaN: nothing
    const BeamEndpoint e = *f.endpoints().begin();
    const double x = i < 2 ? 0.1 : 0.2;
    EXPECT_NEAR(e.point.x(), x, 1e-12);
    EXPECT_NEAR(e.point.y(), -2.0, 1e-12);
    EXPECT_NEAR(e.origin.x(), x, 1e-12);
    EXPECT_EQ(e.beam, 0);
    ASSERT_EQ(f.no_return().size(), 1u);
    EXPECT_NEAR((*f.no_return().begin()).first.x(), 1.0, 1e-12);
  }
}

}  // namespace
}  // namespace ctxmap::slam
