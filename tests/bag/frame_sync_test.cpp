#include "ctxmap/bag/frame_sync.hpp"

#include <gtest/gtest.h>

namespace ctxmap::bag {
namespace {

struct Out {
  std::vector<std::int64_t> stamps;
  std::vector<std::vector<int>> items;  // -1 = none
};

FrameSync<int> make(Out& out, std::vector<std::int64_t> tol, std::int64_t window) {
  return FrameSync<int>(std::move(tol), window, [&out](FrameSync<int>::Frame&& f) {
    out.stamps.push_back(f.stamp_ns);
    std::vector<int> v;
    for (const auto& i : f.items) v.push_back(i ? *i : -1);
    out.items.push_back(v);
  });
}

TEST(FrameSync, NearestWithinToleranceOnePerFrame) {
  Out out;
  auto sync = make(out, {40, 40}, 100);
  sync.add_frame(1000, 0);
  sync.add(0, 1010, 1);  // sensor 0 near frame 1000
  sync.add(1, 1030, 2);  // sensor 1: two candidates for frame 1000, 1005 is nearer
  sync.add(1, 1005, 3);
  sync.add_frame(1100, 0);
  sync.add(0, 1160, 4);  // 60 from 1100: beyond the tolerance
  sync.add_frame(1200, 0);
  sync.add_frame(1300, 0);
  sync.finish();
  ASSERT_EQ(out.stamps, (std::vector<std::int64_t>{1000, 1100, 1200, 1300}));
  EXPECT_EQ(out.items[0], (std::vector<int>{1, 3}));
  EXPECT_EQ(out.items[1], (std::vector<int>{-1, -1}));
  EXPECT_EQ(sync.counts(0).matched, 1u);
  EXPECT_EQ(sync.counts(0).unmatched, 1u);
  EXPECT_EQ(sync.counts(1).matched, 1u);
  EXPECT_EQ(sync.counts(1).superseded, 1u);
}

TEST(FrameSync, MessageArrivingBeforeItsFrameStillMatches) {
  Out out;
  auto sync = make(out, {40}, 100);
  sync.add(0, 995, 7);  // an image logged just before the scan that opens its frame
  sync.add_frame(1000, 0);
  sync.finish();
  EXPECT_EQ(out.items[0], (std::vector<int>{7}));
}

TEST(FrameSync, LateMessagesAndBackwardStampsAreCounted) {
  Out out;
  auto sync = make(out, {40}, 50);
  sync.add_frame(1000, 0);
  sync.add_frame(1100, 0);  // frame 1000 is written: 1100 > 1000 + 50
  EXPECT_EQ(out.stamps.size(), 1u);
  sync.add(0, 1010, 1);  // belonged to the written frame
  EXPECT_FALSE(sync.add_frame(1050, 0));
  sync.finish();
  EXPECT_EQ(sync.counts(0).late, 1u);
  EXPECT_EQ(sync.backwards(), 1u);
  EXPECT_EQ(out.stamps, (std::vector<std::int64_t>{1000, 1100}));
}

TEST(FrameSync, HoldsOnlyTheWindow) {
  Out out;
  auto sync = make(out, {10}, 100);
  for (int i = 0; i < 1000; ++i) {
    sync.add_frame(i * 100, 0);
    EXPECT_GE(out.stamps.size() + 3, static_cast<std::size_t>(i + 1));
  }
  sync.finish();
  EXPECT_EQ(out.stamps.size(), 1000u);
}

TEST(FrameSync, HalfMedianPeriod) {
  EXPECT_EQ(half_median_period_ns({0, 100, 200, 1000, 1100}), 50);
  EXPECT_EQ(half_median_period_ns({5}), 0);
}

}  // namespace
}  // namespace ctxmap::bag
