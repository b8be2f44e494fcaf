#include "ctxmap/eval/map_completeness.hpp"

#include <gtest/gtest.h>

namespace ctxmap::eval {
namespace {

constexpr double kCell = 0.05;

// The centre of cell (ix, iy).
core::Vec2 centre(int ix, int iy) {
  return {(ix + 0.5) * kCell, (iy + 0.5) * kCell};
}

io::GtObject object(int id, std::string cls, std::string name = "") {
  io::GtObject o;
  o.id = id;
  o.class_name = std::move(cls);
  o.name = name.empty() ? "obj" + std::to_string(id) : std::move(name);
  return o;
}

void hit(ObjectCellCounter& c, int id, int ix, int iy, int times) {
  for (int k = 0; k < times; ++k) c.add(id, centre(ix, iy) + core::Vec2(0.001 * k, -0.001 * k));
}

TEST(MapCompleteness, CellsAreThoseHitAtLeastMinHitsTimes) {
  ObjectCellCounter c(kCell);
  hit(c, 1, 0, 0, 3);
  hit(c, 1, 1, 0, 4);
  hit(c, 1, 5, 5, 3);
  hit(c, 1, 10, 10, 2);  // too few hits: not a cell of the object
  // A GM point in (0, 0) covers (0, 0) and its neighbour (1, 0), not (5, 5).
  const auto m = evaluate_completeness(c, {centre(0, 0)}, {object(1, "pallet")}, 3);
  ASSERT_EQ(m.objects.size(), 1u);
  EXPECT_EQ(m.objects[0].cells, 3);
  EXPECT_EQ(m.objects[0].covered, 2);
  EXPECT_DOUBLE_EQ(m.overall, 2.0 / 3.0);
  EXPECT_EQ(c.beams(), 12u);
}

TEST(MapCompleteness, MinHitsDecidesWhichCellsCount) {
  ObjectCellCounter c(kCell);
  hit(c, 1, 0, 0, 3);
  hit(c, 1, 10, 10, 2);
  const std::vector<io::GtObject> objects = {object(1, "pallet")};
  const std::vector<core::Vec2> gm = {centre(0, 0)};
  EXPECT_EQ(evaluate_completeness(c, gm, objects, 2).cells, 2);
  EXPECT_DOUBLE_EQ(evaluate_completeness(c, gm, objects, 2).overall, 0.5);
  EXPECT_DOUBLE_EQ(evaluate_completeness(c, gm, objects, 1).overall, 0.5);
  // No cell at all: the object is not listed and the overall figure has nothing to count.
  const auto none = evaluate_completeness(c, gm, objects, 4);
  EXPECT_EQ(none.cells, 0);
  EXPECT_TRUE(none.objects.empty());
  EXPECT_TRUE(none.classes.empty());
  EXPECT_DOUBLE_EQ(none.overall, 0.0);
}

// Cells every third along a row; GM points on three of them cover exactly those three (the
// neighbourhood of one never reaches the next).
TEST(MapCompleteness, AGmMissingCellsGivesTheExactFraction) {
  ObjectCellCounter c(kCell);
  for (int k = 0; k < 8; ++k) hit(c, 7, 3 * k, 2, 3);
  const std::vector<core::Vec2> gm = {centre(0, 2), centre(3, 2), centre(6, 2)};
  const auto m = evaluate_completeness(c, gm, {object(7, "barrier")}, 3);
  EXPECT_EQ(m.cells, 8);
  EXPECT_EQ(m.covered, 3);
  EXPECT_DOUBLE_EQ(m.overall, 0.375);
}

TEST(MapCompleteness, ANeighbourCellCoversAndTwoCellsAwayDoesNot) {
  ObjectCellCounter c(kCell);
  hit(c, 1, 0, 0, 3);    // [0, 0.05) x [0, 0.05)
  hit(c, 2, -1, -1, 3);  // [-0.05, 0) x [-0.05, 0): cells left of and below the origin
  const std::vector<io::GtObject> objects = {object(1, "a"), object(2, "b")};
  // x = 0.0999 lies in cell 1 (a neighbour of cell 0), x = 0.1001 in cell 2.
  auto m = evaluate_completeness(c, {{0.0999, 0.0999}}, objects, 3);
  EXPECT_EQ(m.objects[0].covered, 1);
  EXPECT_EQ(m.objects[1].covered, 0);  // cell (1, 1) is two cells from (-1, -1)
  m = evaluate_completeness(c, {{0.1001, 0.02}}, objects, 3);
  EXPECT_EQ(m.objects[0].covered, 0);
  // Diagonal neighbours count (Chebyshev distance one), across the origin too.
  m = evaluate_completeness(c, {{0.01, 0.01}}, objects, 3);
  EXPECT_EQ(m.objects[0].covered, 1);
  EXPECT_EQ(m.objects[1].covered, 1);
  m = evaluate_completeness(c, {{-0.0501, -0.0501}}, objects, 3);  // cell (-2, -2)
  EXPECT_EQ(m.objects[0].covered, 0);
  EXPECT_EQ(m.objects[1].covered, 1);
}

// Classes and the overall figure pool cells: a class with a 1-cell object fully covered and a
// 3-cell object one third covered is 2 / 4, not the mean of 1 and 1/3.
TEST(MapCompleteness, ClassesAndOverallArePooledOverCells) {
  ObjectCellCounter c(kCell);
  hit(c, 1, 0, 0, 3);
  hit(c, 2, 20, 0, 3);
  hit(c, 2, 30, 0, 3);
  hit(c, 2, 40, 0, 3);
  hit(c, 3, 60, 0, 3);
  hit(c, 0, 80, 0, 9);   // structure (id 0) is no object
  hit(c, 99, 90, 0, 9);  // an id the ground truth does not list
  const std::vector<io::GtObject> objects = {object(1, "Pallet"), object(2, "pallet"),
                                             object(3, "rack")};
  const auto m = evaluate_completeness(c, {centre(0, 0), centre(20, 0)}, objects, 3);
  ASSERT_EQ(m.classes.size(), 2u);
  EXPECT_EQ(m.classes[0].name, "pallet");
  EXPECT_EQ(m.classes[0].objects, 2);
  EXPECT_EQ(m.classes[0].cells, 4);
  EXPECT_DOUBLE_EQ(m.classes[0].completeness, 0.5);
  EXPECT_EQ(m.classes[1].name, "rack");
  EXPECT_DOUBLE_EQ(m.classes[1].completeness, 0.0);
  EXPECT_EQ(m.cells, 5);
  EXPECT_DOUBLE_EQ(m.overall, 0.4);
  const auto worst = worst_objects(m, 2);
  ASSERT_EQ(worst.size(), 2u);
  EXPECT_EQ(worst[0].id, 3);
  EXPECT_EQ(worst[1].id, 2);
  const auto j = to_json(m);
  EXPECT_EQ(j.at("objects").size(), 3u);
  EXPECT_EQ(j.at("classes")[0].at("cells"), 4);
  EXPECT_FALSE(to_json(m, false).contains("objects"));
}

}  // namespace
}  // namespace ctxmap::eval
