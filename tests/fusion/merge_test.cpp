#include "ctxmap/fusion/merge.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>

#include "ctxmap/association/observation.hpp"

namespace ctxmap::fusion {
namespace {

using association::cell_key;

ObjectLabel object(int instance, std::string cls, std::vector<std::int64_t> cells) {
  ObjectLabel o;
  o.instance = instance;
  o.class_name = std::move(cls);
  o.views = 1;
  o.footprint = std::move(cells);
  return o;
}

// No evidence threshold and no size limit: the join rule of the names alone.
const MergeLimits kUnlimited{0.0, 0.0, 0.0, 0.05};

// Case-blind, as the pipeline's eval::normalize_class is for these names.
bool same_class(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}

// Pieces of one mask join when named alike, and only then: a pallet's two stringers are one
// pallet, the pallet jack under it and the wall the mask bled onto stay apart.
TEST(MergePieces, JoinsPiecesOfOneMaskNamedAlike) {
  const std::vector<ObjectLabel> objects = {
      object(1, "pallet", {cell_key(0, 0)}),      object(2, "Pallet", {cell_key(5, 0)}),
      object(3, "pallet jack", {cell_key(0, 2)}), object(4, "unknown", {cell_key(9, 9)}),
      object(5, "unknown", {cell_key(9, 8)}),     object(6, "pallet", {cell_key(40, 0)}),
      object(7, "pallet", {cell_key(6, 0)})};
  const std::vector<std::vector<std::pair<int, int>>> masks_of = {
      {{10, 1}},               // 1: a piece of frame 10's mask 1
      {{10, 1}, {20, 3}},      // 2: pieces of it and of frame 20's mask 3
      {{10, 1}},               // 3: another name
      {{10, 1}},               // 4, 5: unknown names nothing
      {{10, 1}},          {},  // 6: alike, but shares no mask
      {{20, 3}}};              // 7: joins 2 through frame 20, hence 1 as well
  const auto merged = merge_pieces(objects, masks_of, {}, same_class, kUnlimited);
  ASSERT_EQ(merged.size(), 5u);
  EXPECT_EQ(merged[0].instance, 1);
  EXPECT_EQ(merged[0].views, 3);
  EXPECT_EQ(merged[0].footprint,
            (association::Footprint{cell_key(0, 0), cell_key(5, 0), cell_key(6, 0)}));
  EXPECT_EQ(merged[1].instance, 3);
  EXPECT_EQ(merged[2].instance, 4);
  EXPECT_EQ(merged[3].instance, 5);
  EXPECT_EQ(merged[4].instance, 6);
  EXPECT_EQ(merge_pieces(objects, {}, {}, same_class, kUnlimited).size(), objects.size());
}

// Joined objects add up their cell hits, cell by cell, so the share of views stays hits / views.
TEST(MergePieces, AddsCellHits) {
  std::vector<ObjectLabel> objects = {object(1, "pallet", {cell_key(0, 0), cell_key(1, 0)}),
                                      object(2, "pallet", {cell_key(1, 0), cell_key(2, 0)})};
  objects[0].cell_hits = {{cell_key(0, 0), 3}, {cell_key(1, 0), 1}};
  objects[1].cell_hits = {{cell_key(1, 0), 2}, {cell_key(2, 0), 4}};
  const auto merged = merge_pieces(objects, {{{10, 1}}, {{10, 1}}}, {}, same_class, kUnlimited);
  ASSERT_EQ(merged.size(), 1u);
  EXPECT_EQ(merged[0].views, 2);
  EXPECT_EQ(merged[0].cell_hits,
            (std::vector<std::pair<std::int64_t, int>>{
                {cell_key(0, 0), 3}, {cell_key(1, 0), 3}, {cell_key(2, 0), 4}}));
}

// Alike objects within reach cells join, transitively; others and unknowns stay; reach -1 never.
TEST(MergeAlike, JoinsAlikeFootprintsWithinReach) {
  const std::vector<ObjectLabel> objects = {
      object(1, "rack", {cell_key(0, 0)}),    object(2, "Rack", {cell_key(2, 2)}),
      object(3, "rack", {cell_key(4, 0)}),    object(4, "box", {cell_key(1, 0)}),
      object(5, "unknown", {cell_key(0, 1)}), object(6, "unknown", {cell_key(0, 2)}),
      object(7, "rack", {cell_key(10, 10)})};
  const auto merged = merge_alike(objects, 2, same_class, kUnlimited);
  ASSERT_EQ(merged.size(), 5u);
  EXPECT_EQ(merged[0].instance, 1);
  EXPECT_EQ(merged[0].views, 3);  // 1, 2 and, through 2, 3
  EXPECT_EQ(merged[1].instance, 4);
  EXPECT_EQ(merged[2].instance, 5);
  EXPECT_EQ(merged[3].instance, 6);
  EXPECT_EQ(merged[4].instance, 7);
  EXPECT_EQ(merge_alike(objects, -1, same_class, kUnlimited).size(), objects.size());
  EXPECT_EQ(merge_alike(objects, 1, same_class, kUnlimited).size(), objects.size());
}

// Two pallets of a touching row, each observed in four frames, three of them shared; one far
// view's mask holds both. A share of 1/3: no join at pieces_share 0.5, where the two nearer views
// that showed them apart decide; a join at 1/3.
TEST(MergePieces, JoinsOnlyWhatMostViewsShowTogether) {
  const std::vector<ObjectLabel> objects = {object(1, "pallet", {cell_key(0, 0)}),
                                            object(2, "pallet", {cell_key(10, 0)})};
  const std::vector<std::vector<std::pair<int, int>>> masks_of = {{{40, 2}}, {{40, 2}}};
  const std::vector<std::vector<int>> frames_of = {{10, 20, 30, 40}, {20, 30, 40, 50}};
  MergeLimits limits = kUnlimited;
  limits.pieces_share = 0.5;
  EXPECT_EQ(merge_pieces(objects, masks_of, frames_of, same_class, limits).size(), 2u);
  limits.pieces_share = 1.0 / 3.0;
  EXPECT_EQ(merge_pieces(objects, masks_of, frames_of, same_class, limits).size(), 1u);
  // A conveyor's two sides, in one mask in every frame that shows both: share 1.
  const std::vector<std::vector<std::pair<int, int>>> always = {{{20, 1}, {30, 4}, {40, 2}},
                                                                {{20, 1}, {30, 4}, {40, 2}}};
  limits.pieces_share = 1.0;
  EXPECT_EQ(merge_pieces(objects, always, frames_of, same_class, limits).size(), 1u);
}

// Cells x0..x1 by y0..y1 (inclusive).
association::Footprint block(int x0, int x1, int y0, int y1) {
  association::Footprint cells;
  for (int x = x0; x <= x1; ++x)
    for (int y = y0; y <= y1; ++y) cells.push_back(cell_key(x, y));
  std::sort(cells.begin(), cells.end());
  return cells;
}

// Four touching pallets (0.8 x 1.2 m at 0.1 m cells) in a 2 x 2 block, all pieces of one mask:
// under the limit of 1.5 x 4 m two side by side join (1.6 x 1.2 m), a third would make the
// object 1.6 m across either way. Pairs go in instance order: 1 with 2, then 3 with 4.
TEST(MergePieces, StopsAtTheObjectSizeLimit) {
  const std::vector<ObjectLabel> objects = {
      object(1, "pallet", block(0, 7, 0, 11)), object(2, "pallet", block(8, 15, 0, 11)),
      object(3, "pallet", block(0, 7, 12, 23)), object(4, "pallet", block(8, 15, 12, 23))};
  const std::vector<std::vector<std::pair<int, int>>> masks_of(4, {{10, 1}});
  const MergeLimits limits{0.0, 1.5, 4.0, 0.1};
  const auto merged = merge_pieces(objects, masks_of, {}, same_class, limits);
  ASSERT_EQ(merged.size(), 2u);
  EXPECT_EQ(merged[0].instance, 1);
  EXPECT_EQ(merged[0].footprint, block(0, 15, 0, 11));
  EXPECT_EQ(merged[1].instance, 3);
  EXPECT_EQ(merged[1].footprint, block(0, 15, 12, 23));
  // Without a limit the mask's word is final.
  EXPECT_EQ(merge_pieces(objects, masks_of, {}, same_class, kUnlimited).size(), 1u);
  // merge_alike keeps to the same limit.
  EXPECT_EQ(merge_alike(objects, 1, same_class, limits).size(), 2u);
  EXPECT_EQ(merge_alike(objects, 1, same_class, kUnlimited).size(), 1u);
}

}  // namespace
}  // namespace ctxmap::fusion
