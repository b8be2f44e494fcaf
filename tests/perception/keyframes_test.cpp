#include "ctxmap/perception/keyframes.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "ctxmap/core/error.hpp"

namespace ctxmap::perception {
namespace {

struct Frames {
  std::vector<io::FrameRecord> frames;
  core::Trajectory poses;
  void add(core::Pose2 pose, bool image = true) {
    io::FrameRecord r;
    r.index = static_cast<int>(frames.size());
    r.image = image ? "images/x.jpg" : "";
    frames.push_back(r);
    poses.push_back({r.index, 0, pose});
  }
};

TEST(Keyframes, StraightLineEveryMinTranslation) {
  Frames f;
  // 0.1 m steps accumulated, as odometry would: 3 steps are 0.30000000000000004 m, 6 are not 0.6.
  double x = 0.0;
  for (int i = 0; i <= 10; ++i, x += 0.1) f.add({x, 0.0, 0.0});
  EXPECT_EQ(select_keyframes(f.frames, f.poses, {}), (std::vector<std::size_t>{0, 3, 6, 9}));
}

TEST(Keyframes, TurnInPlaceEveryMinRotation) {
  Frames f;
  const double step = 5.0 * std::numbers::pi / 180.0;
  double theta = 0.0;
  for (int i = 0; i <= 18; ++i, theta += step) f.add({1.0, 2.0, theta});
  EXPECT_EQ(select_keyframes(f.frames, f.poses, {}),
            (std::vector<std::size_t>{0, 3, 6, 9, 12, 15, 18}));
}

TEST(Keyframes, FramesWithoutImageAreSkipped) {
  Frames f;
  f.add({0.0, 0.0, 0.0}, false);
  f.add({0.1, 0.0, 0.0});         // first frame with an image
  f.add({0.5, 0.0, 0.0}, false);  // far enough, but no image
  f.add({0.45, 0.0, 0.0});
  EXPECT_EQ(select_keyframes(f.frames, f.poses, {}), (std::vector<std::size_t>{1, 3}));
}

TEST(Keyframes, TurnAcrossPiWraps) {
  Frames f;
  f.add({0.0, 0.0, std::numbers::pi - 0.05});
  f.add({0.0, 0.0, -std::numbers::pi + 0.05});  // 0.1 rad = 5.7 deg, not 354 deg
  EXPECT_EQ(select_keyframes(f.frames, f.poses, {}), (std::vector<std::size_t>{0}));
}

TEST(Keyframes, PoseCountMustMatch) {
  Frames f;
  f.add({});
  f.poses.clear();
  EXPECT_THROW(select_keyframes(f.frames, f.poses, {}), core::Error);
}

}  // namespace
}  // namespace ctxmap::perception
