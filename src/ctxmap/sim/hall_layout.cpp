#include "ctxmap/sim/hall_layout.hpp"

#include <algorithm>
#include <cmath>

namespace ctxmap::sim {
namespace {

constexpr double kWallThickness = 0.2;

double mm(double v) {
  return std::round(v * 1000.0) / 1000.0;
}

// Lane centres along one axis: optional wall bands at both ends, then lane, block, lane, ...
// Bands hold what stands on the walls; a small hall drops them rather than its blocks.
std::vector<double> lane_centres(double extent, double lane, double target, core::Rng& rng) {
  double band = rng.uniform(1.8, 2.8);
  double band_lo = band, band_hi = band;
  const double min_block = 5.0;
  if (extent - 2 * lane - 2 * band < min_block) {
    band_lo = rng.bernoulli(0.5) ? band : 0.0;
    band_hi = band - band_lo;
    if (extent - 2 * lane - band < min_block) band_lo = band_hi = 0.0;
  }
  const double inner = extent - band_lo - band_hi;
  const int blocks = std::max(1, static_cast<int>(std::lround((inner - lane) / (target + lane))));
  const double block = (inner - lane * (blocks + 1)) / blocks;
  std::vector<double> centres;
  for (int i = 0; i <= blocks; ++i)
    centres.push_back(mm(band_lo + 0.5 * lane + i * (block + lane)));
  return centres;
}

std::vector<BlockKind> draw_kinds(std::size_t count, const LayoutStyle& style, core::Rng& rng) {
  // The heaviest kind (or every weighted kind) once, the rest by weight, then shuffled.
  std::vector<BlockKind> kinds;
  const auto heaviest = std::max_element(style.kind_weights.begin(), style.kind_weights.end());
  for (int k = 0; k < 4; ++k)
    if ((style.every_kind ? style.kind_weights[k] > 0
                          : k == heaviest - style.kind_weights.begin()) &&
        kinds.size() < count)
      kinds.push_back(static_cast<BlockKind>(k));
  double total = 0;
  for (double w : style.kind_weights) total += w;
  while (kinds.size() < count) {
    double r = rng.uniform(0, total);
    int k = 0;
    while (k < 3 && r >= style.kind_weights[k]) r -= style.kind_weights[k++];
    kinds.push_back(static_cast<BlockKind>(k));
  }
  for (std::size_t i = kinds.size(); i > 1; --i)
    std::swap(kinds[i - 1], kinds[static_cast<std::size_t>(rng.uniform() * i) % i]);
  return kinds;
}

// Interior walls along the edges of the cut-off rectangle that are not hall walls, with their
// faces on the edges so the reachable floor keeps its full size.
void add_cut_walls(HallLayout& layout, double x0, double y0, double x1, double y1) {
  const double h = 0.5 * kWallThickness;
  auto wall = [&](double ax, double ay, double bx, double by) {
    WallSpec w;
    w.from = {mm(ax), mm(ay)};
    w.to = {mm(bx), mm(by)};
    w.thickness = kWallThickness;
    layout.walls.push_back(w);
  };
  if (x0 > 0) wall(x0 + h, y0, x0 + h, y1);
  if (x1 < layout.size_x) wall(x1 - h, y0, x1 - h, y1);
  if (y0 > 0) wall(x0, y0 + h, x1, y0 + h);
  if (y1 < layout.size_y) wall(x0, y1 - h, x1, y1 - h);
  layout.blocked.push_back(Box2::axis_aligned(x0, y0, x1, y1));
}

void cut_block(HallLayout& layout, const HallBlock& b, int nbx, int nby) {
  const double x0 = b.ix == 0 ? 0.0 : b.x0, x1 = b.ix == nbx - 1 ? layout.size_x : b.x1;
  const double y0 = b.iy == 0 ? 0.0 : b.y0, y1 = b.iy == nby - 1 ? layout.size_y : b.y1;
  add_cut_walls(layout, x0, y0, x1, y1);
}

}  // namespace

const char* block_kind_name(BlockKind kind) {
  switch (kind) {
    case BlockKind::kRacks:
      return "racks";
    case BlockKind::kStaging:
      return "staging";
    case BlockKind::kWorkshop:
      return "workshop";
    case BlockKind::kYard:
      return "yard";
  }
  return "?";
}

bool HallLayout::is_blocked(const Box2& box) const {
  for (const Box2& b : blocked)
    if (overlap_depth(b, box) > 1e-6) return true;
  return false;
}

HallLayout make_layout(double size_x, double size_y, const LayoutStyle& style, core::Rng& rng) {
  HallLayout layout;
  layout.size_x = size_x;
  layout.size_y = size_y;
  layout.lane_width = mm(rng.uniform(2.0, 2.8));
  const double lane = layout.lane_width;
  layout.lane_x = lane_centres(size_x, lane, style.block_target_x * rng.uniform(0.8, 1.25), rng);
  layout.lane_y = lane_centres(size_y, lane, style.block_target_y * rng.uniform(0.8, 1.25), rng);
  const int nbx = static_cast<int>(layout.lane_x.size()) - 1;
  const int nby = static_cast<int>(layout.lane_y.size()) - 1;
  std::vector<HallBlock> blocks;
  for (int iy = 0; iy < nby; ++iy)
    for (int ix = 0; ix < nbx; ++ix) {
      HallBlock b;
      b.ix = ix, b.iy = iy;
      b.x0 = mm(layout.lane_x[ix] + 0.5 * lane), b.x1 = mm(layout.lane_x[ix + 1] - 0.5 * lane);
      b.y0 = mm(layout.lane_y[iy] + 0.5 * lane), b.y1 = mm(layout.lane_y[iy + 1] - 0.5 * lane);
      blocks.push_back(b);
    }
  // L: a corner block with everything behind it; U: a middle block of the top or bottom row.
  const double shape_draw = rng.uniform();
  int cut = -1;
  if (nbx >= 3 && nby >= 2 && shape_draw < 0.3) {
    layout.shape = "U";
    const int ix = 1 + static_cast<int>(rng.uniform() * (nbx - 2));
    cut = (rng.bernoulli(0.5) ? nby - 1 : 0) * nbx + ix;
  } else if (nbx >= 2 && nby >= 2 && shape_draw < 0.65) {
    layout.shape = "L";
    const int corner = static_cast<int>(rng.uniform() * 4) % 4;
    cut = ((corner & 2) ? nby - 1 : 0) * nbx + ((corner & 1) ? nbx - 1 : 0);
  }
  if (cut >= 0) {
    cut_block(layout, blocks[cut], nbx, nby);
    blocks.erase(blocks.begin() + cut);
  }
  const std::vector<BlockKind> kinds = draw_kinds(blocks.size(), style, rng);
  for (std::size_t i = 0; i < blocks.size(); ++i) blocks[i].kind = kinds[i];
  layout.blocks = std::move(blocks);
  const double ylo = layout.lane_y.front() - 0.5 * lane, yhi = layout.lane_y.back() + 0.5 * lane;
  const double xlo = layout.lane_x.front() - 0.5 * lane, xhi = layout.lane_x.back() + 0.5 * lane;
  for (double x : layout.lane_x)
    layout.lanes.push_back(Box2::axis_aligned(x - 0.5 * lane, ylo, x + 0.5 * lane, yhi));
  for (double y : layout.lane_y)
    layout.lanes.push_back(Box2::axis_aligned(xlo, y - 0.5 * lane, xhi, y + 0.5 * lane));
  return layout;
}

}  // namespace ctxmap::sim
