#include "ctxmap/fusion/grow.hpp"

#include <gtest/gtest.h>

namespace ctxmap::fusion {
namespace {

SemanticPoint at(double x, double y, int instance = 0, const char* cls = kUnlabeled) {
  SemanticPoint p;
  p.p = core::Vec2(x, y);
  p.instance = instance;
  p.class_name = cls;
  p.movability = instance > 0 ? core::Movability::kMovable : core::Movability::kUnknown;
  return p;
}

// The pipeline's object-size limit (association's default 1.5 x 4 m).
GrowConfig grow_config() {
  GrowConfig c;
  c.max_width = 1.5;
  c.max_length = 4.0;
  return c;
}

// A box's front (labelled) and its unseen side (unlabeled, 10 cm steps) join; a wall the box
// stands against would make it 6 m long and stays; a group between two objects, one beside an
// unknown cluster only, and one 30 cm away stay unlabeled.
TEST(Grow, UnseenFacesJoinTheirObjectWallsDoNot) {
  std::vector<SemanticPoint> pts;
  for (int i = 0; i <= 5; ++i) pts.push_back(at(0.1 * i, 0.0, 1, "box"));         // 0..5: the front
  for (int i = 1; i <= 4; ++i) pts.push_back(at(0.5, 0.1 * i));                   // 6..9: its side
  for (int i = 0; i <= 60; ++i) pts.push_back(at(-0.1 * i, 0.12));                // 10..70: a wall
  for (int i = 0; i <= 3; ++i) pts.push_back(at(10.0 + 0.1 * i, 0.0, 2, "box"));  // 71..74
  for (int i = 0; i <= 3; ++i) pts.push_back(at(10.5 + 0.1 * i, 0.0, 3, "pallet"));  // 75..78
  pts.push_back(at(10.4, 0.0));  // 79: between 2, 3
  for (int i = 0; i <= 3; ++i) pts.push_back(at(20.0 + 0.1 * i, 0.0, 4, "unknown"));  // 80..83
  pts.push_back(at(20.4, 0.0));  // 84: beside unknown
  pts.push_back(at(10.0, 0.3));  // 85: 30 cm off box 2
  std::vector<SemanticPoint> grown = pts;
  const std::size_t joined = grow_into_unlabeled(grown, grow_config());
  EXPECT_EQ(joined, 4u);
  for (int i = 6; i <= 9; ++i) {
    EXPECT_EQ(grown[i].instance, 1) << i;
    EXPECT_EQ(grown[i].class_name, "box");
    EXPECT_EQ(grown[i].movability, core::Movability::kMovable);
  }
  for (int i : {10, 40, 70, 79, 84, 85}) EXPECT_EQ(grown[i].instance, 0) << i;
  // A wall stub (0.8 m) keeps the box object-sized and joins too: the price of the rule.
  std::vector<SemanticPoint> stub(pts.begin(), pts.begin() + 19);
  EXPECT_EQ(grow_into_unlabeled(stub, grow_config()), 4u + 9u);
  GrowConfig off = grow_config();
  off.gap = 0.0;
  std::vector<SemanticPoint> untouched = pts;
  EXPECT_EQ(grow_into_unlabeled(untouched, off), 0u);
}

}  // namespace
}  // namespace ctxmap::fusion
