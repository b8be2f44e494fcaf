#include "ctxmap/association/footprint.hpp"

#include <gtest/gtest.h>

#include "ctxmap/core/error.hpp"

namespace ctxmap::association {
namespace {

// Cells [x0, x0 + w) x [y0, y0 + h), built directly so the expected answers are hand-countable.
Footprint rect(int x0, int y0, int w, int h) {
  Footprint f;
  for (int x = x0; x < x0 + w; ++x)
    for (int y = y0; y < y0 + h; ++y) f.push_back(cell_key(x, y));
  std::sort(f.begin(), f.end());
  return f;
}

TEST(FootprintIou, DisjointIsZero) {
  EXPECT_DOUBLE_EQ(footprint_iou(rect(0, 0, 2, 2), rect(5, 5, 2, 2)), 0.0);
}

TEST(FootprintIou, IdenticalIsOne) {
  EXPECT_DOUBLE_EQ(footprint_iou(rect(-3, -1, 4, 3), rect(-3, -1, 4, 3)), 1.0);
}

TEST(FootprintIou, BothEmptyIsZero) {
  EXPECT_DOUBLE_EQ(footprint_iou({}, {}), 0.0);
}

TEST(FootprintIou, PartialOverlaps) {
  // 2x2 at (0,0) vs 2x3 at (1,0): common column x=1, y=0..1 -> 2 cells; union 4 + 6 - 2 = 8.
  EXPECT_DOUBLE_EQ(footprint_iou(rect(0, 0, 2, 2), rect(1, 0, 2, 3)), 2.0 / 8.0);
  // 2x2 inside 2x3: 4 / 6.
  EXPECT_DOUBLE_EQ(footprint_iou(rect(0, 0, 2, 2), rect(0, 0, 2, 3)), 4.0 / 6.0);
  // Across negative coordinates: 3x3 at (-2,-2) vs 3x3 at (-1,-1): 2x2 common, union 14.
  EXPECT_DOUBLE_EQ(footprint_iou(rect(-2, -2, 3, 3), rect(-1, -1, 3, 3)), 4.0 / 14.0);
}

TEST(FootprintUnion, SortedUnique) {
  const Footprint u = footprint_union(rect(0, 0, 2, 2), rect(1, 0, 2, 3));
  EXPECT_EQ(u.size(), 8u);
  EXPECT_TRUE(std::is_sorted(u.begin(), u.end()));
  EXPECT_EQ(std::adjacent_find(u.begin(), u.end()), u.end());
}

TEST(MakeFootprint, CellsContainingPoints) {
  // Two points in one cell, one in the next, one in a negative cell (floor, not truncation).
  const Footprint f =
      make_footprint({{0.01, 0.02}, {0.04, 0.04}, {0.06, 0.01}, {-0.01, -0.01}}, 0.05, 0);
  Footprint expected = {cell_key(0, 0), cell_key(1, 0), cell_key(-1, -1)};
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(f, expected);
}

TEST(MakeFootprint, DilationGrowsSquare) {
  EXPECT_EQ(make_footprint({{0.5, 0.5}}, 1.0, 1), rect(-1, -1, 3, 3));
  EXPECT_EQ(make_footprint({{0.5, 0.5}}, 1.0, 2), rect(-2, -2, 5, 5));
  // Two adjacent cells dilated by 1: 4x3, overlapping squares merged.
  EXPECT_EQ(make_footprint({{0.5, 0.5}, {1.5, 0.5}}, 1.0, 1), rect(-1, -1, 4, 3));
}

TEST(MakeFootprint, RejectsBadArguments) {
  EXPECT_THROW(make_footprint({{0, 0}}, 0.0, 0), core::Error);
  EXPECT_THROW(make_footprint({{0, 0}}, 0.05, -1), core::Error);
  EXPECT_TRUE(make_footprint({}, 0.05, 1).empty());
}

// A right triangle of cells (0,0), (4,0), (0,4): its hull holds the 15 cells with x + y <= 4.
// A 1.2 x 0.8 m pallet at 0.1 m cells, and a diagonal line: the rectangle may turn.
TEST(FitsRectangle, MeasuresTheCellsInAnyOrientation) {
  const Footprint pallet = rect(0, 0, 12, 8);
  EXPECT_TRUE(fits_rectangle(pallet, 0.1, 0.85, 1.25));
  EXPECT_FALSE(fits_rectangle(pallet, 0.1, 0.75, 1.25));
  EXPECT_FALSE(fits_rectangle(pallet, 0.1, 0.85, 1.15));
  // A diagonal line of 21 cells: centres 2.83 m apart, one cell wide across.
  Footprint diagonal;
  for (int k = 0; k <= 20; ++k) diagonal.push_back(cell_key(k, k));
  std::sort(diagonal.begin(), diagonal.end());
  EXPECT_TRUE(fits_rectangle(diagonal, 0.1, 0.2, 3.0));
  EXPECT_FALSE(fits_rectangle(diagonal, 0.1, 0.2, 2.8));
  EXPECT_TRUE(fits_rectangle({}, 0.1, 1.0, 1.0));
  EXPECT_FALSE(fits_rectangle(pallet, 0.1, 0.0, 4.0));
}

TEST(HullCells, FillsTheHullOfTheCells) {
  const Footprint corners = {cell_key(0, 0), cell_key(4, 0), cell_key(0, 4)};
  const Footprint filled = hull_cells(corners);
  EXPECT_EQ(filled.size(), 15u);
  for (std::int64_t key : filled) EXPECT_LE(cell_x(key) + cell_y(key), 4);
  EXPECT_TRUE(std::is_sorted(filled.begin(), filled.end()));
  // Collinear cells: the segment between the ends; one cell or none: as given.
  const Footprint line = hull_cells({cell_key(-2, 1), cell_key(1, 1)});
  EXPECT_EQ(line, (Footprint{cell_key(-2, 1), cell_key(-1, 1), cell_key(0, 1), cell_key(1, 1)}));
  EXPECT_EQ(hull_cells({cell_key(3, 3)}), (Footprint{cell_key(3, 3)}));
  EXPECT_TRUE(hull_cells({}).empty());
}

}  // namespace
}  // namespace ctxmap::association
