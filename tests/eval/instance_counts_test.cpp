#include "ctxmap/eval/instance_counts.hpp"

#include <gtest/gtest.h>

#include "ctxmap/core/error.hpp"

namespace ctxmap::eval {
namespace {

// Map points built from (true instance, predicted instance) pairs; true instance 0 is void.
struct Points {
  std::vector<fusion::SemanticPoint> predicted;
  std::vector<GtPointLabel> truth;
  void add(int gt, int pred, int count) {
    for (int k = 0; k < count; ++k) {
      fusion::SemanticPoint p;
      p.p = core::Vec2::Zero();
      p.instance = pred;
      predicted.push_back(p);
      GtPointLabel t;
      t.void_point = gt == 0;
      t.instance = gt;
      truth.push_back(t);
    }
  }
  InstanceCounts count(double share = 0.2) const {
    return count_instances(predicted, truth, share);
  }
};

TEST(InstanceCounts, OneObjectInTwoHalvesIsSplit) {
  Points p;
  p.add(1, 10, 5);
  p.add(1, 11, 5);
  const auto c = p.count();
  EXPECT_EQ(c.gt, 1);
  EXPECT_EQ(c.predicted, 2);
  EXPECT_EQ(c.split, 1);
  EXPECT_EQ(c.merged, 0);
}

TEST(InstanceCounts, TwoObjectsInOneSegmentAreBothMerged) {
  Points p;
  p.add(1, 10, 10);
  p.add(2, 10, 10);
  const auto c = p.count();
  EXPECT_EQ(c.gt, 2);
  EXPECT_EQ(c.predicted, 1);
  EXPECT_EQ(c.merged, 2);
  EXPECT_EQ(c.split, 0);
}

TEST(InstanceCounts, SmallSharesAreNeitherSplitNorMerged) {
  Points p;
  p.add(1, 10, 9);
  p.add(1, 11, 1);  // 10 % of object 1
  p.add(2, 10, 1);  // 10 % of object 2 lies in object 1's segment
  p.add(2, 12, 9);
  const auto c = p.count();
  EXPECT_EQ(c.split, 0);
  EXPECT_EQ(c.merged, 0);
  EXPECT_EQ(c.predicted, 3);
}

TEST(InstanceCounts, TheShareThresholdIsInclusive) {
  Points p;
  p.add(1, 10, 8);
  p.add(1, 11, 2);  // exactly 20 %
  EXPECT_EQ(p.count(0.2).split, 1);
  EXPECT_EQ(p.count(0.25).split, 0);
}

// A segment holding 40 % of a rack and all of a pallet merges both, though the rack's largest
// segment is another one; the rack is split as well.
TEST(InstanceCounts, MergedAndSplitAtOnce) {
  Points p;
  p.add(1, 10, 60);
  p.add(1, 11, 40);
  p.add(2, 11, 20);
  const auto c = p.count();
  EXPECT_EQ(c.split, 1);
  EXPECT_EQ(c.merged, 2);
  EXPECT_EQ(c.split_ids, std::vector<int>{1});
  EXPECT_EQ(c.merged_ids, (std::vector<int>{1, 2}));
}

// Void points count nowhere; unassigned points (instance 0) count in the object's size only.
TEST(InstanceCounts, VoidAndUnassignedPoints) {
  Points p;
  p.add(0, 10, 50);  // void points in segment 10: no true instance to merge with
  p.add(1, 10, 3);
  p.add(1, 0, 7);   // 70 % of object 1 unassigned
  p.add(1, 11, 1);  // 9 %: below the share
  const auto c = p.count();
  EXPECT_EQ(c.gt, 1);
  EXPECT_EQ(c.predicted, 2);
  EXPECT_EQ(c.merged, 0);
  EXPECT_EQ(c.split, 0);
}

TEST(InstanceCounts, LengthMismatchIsAnError) {
  Points p;
  p.add(1, 1, 2);
  p.truth.pop_back();
  EXPECT_THROW(p.count(), core::Error);
}

}  // namespace
}  // namespace ctxmap::eval
