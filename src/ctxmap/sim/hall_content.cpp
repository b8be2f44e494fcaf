#include "ctxmap/sim/hall_content.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "ctxmap/sim/hall_groups.hpp"

namespace ctxmap::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kHalfPi = 0.5 * std::numbers::pi;
constexpr double kBayLength = 2.74, kBayDepth = 1.08;

double mm(double v) {
  return std::round(v * 1000.0) / 1000.0;
}

Group draw_group(const GroupMix& mix, core::Rng& rng) {
  double total = 0;
  for (double w : mix.weights) total += w;
  double r = rng.uniform(0, total);
  int g = 0;
  while (g < kGroupCount - 1 && r >= mix.weights[g]) r -= mix.weights[g++];
  return static_cast<Group>(g);
}

// Groups one after another along the strip, touching or with a small gap between them.
void fill_strip(Placer& placer, const Strip& strip, const GroupMix& mix, core::Rng& rng) {
  double a = strip.a0 + rng.uniform(0, 1.0);
  while (a < strip.a1 - 0.5) {
    const double used = place_group(draw_group(mix, rng), placer, strip, a, rng);
    a += used > 0 ? used + (rng.bernoulli(0.45) ? 0.0 : rng.uniform(0.2, 1.2)) : 0.5;
  }
}

void keep_corridor(Placer& placer, const HallBlock& b, double y, double clear) {
  placer.keep_clear(Box2::axis_aligned(b.x0, y - clear, b.x1, y + clear));
}

GroupMix block_mix(BlockKind kind) {
  GroupMix m;
  if (kind == BlockKind::kStaging) m.weights = {3, 0, 0.2, 0, 0, 0.3, 0.6, 0.4, 0.4};
  if (kind == BlockKind::kWorkshop) m.weights = {0.3, 0.3, 0.6, 1.2, 1.0, 0.3, 0.1, 0.4, 0.4};
  return m;
}

struct RackLine {
  double y, x_start, x_end;
};

// Row depths from the bottom: single rows at the block edges, back-to-back pairs between. The
// aisles widen a little to use the block; what is left (`slack`) is floor beside the rows.
std::vector<double> rack_rows(double height, double aisle, double& aisle_out, double& slack) {
  int n = 1;
  auto total = [&](int rows, double a) {
    return rows == 1 ? 2 * kBayDepth : 2 * kBayDepth + (rows - 2) * 2 * kBayDepth + (rows - 1) * a;
  };
  while (total(n + 1, aisle) <= height) ++n;
  if (total(n, aisle) > height) return {};
  aisle_out = aisle;
  if (n > 1) aisle_out = std::min({4.0, aisle + 0.5, aisle + (height - total(n, aisle)) / (n - 1)});
  aisle_out = std::floor(aisle_out * 1000.0) / 1000.0;
  slack = height - total(n, aisle_out);
  std::vector<double> depths;
  for (int i = 0; i < n; ++i)
    depths.push_back(n == 1 || (i > 0 && i < n - 1) ? 2 * kBayDepth : kBayDepth);
  return depths;
}

void rack_extras(Placer& placer, const std::vector<RackLine>& lines,
                 const std::vector<AisleSpec>& aisles, core::Rng& rng) {
  for (const RackLine& l : lines)
    for (const bool left : {true, false}) {
      if (!rng.bernoulli(0.3)) continue;
      const double end = left ? l.x_start : l.x_end, dir = left ? -1.0 : 1.0;
      std::vector<ObjectSpec> stack;
      double len = 0;
      if (rng.bernoulli(0.4)) {
        stack = carrier_stack(false), len = 1.58;
      } else if (rng.bernoulli(0.5)) {
        stack = {make_object("person")}, len = 0.32;
      } else {
        const int kind = static_cast<int>(rng.uniform() * kGoodsKinds) % kGoodsKinds;
        stack = goods_stack(kind, rng), len = goods_extent(kind).x();
      }
      stack[0].pose = {end + dir * 0.5 * len, l.y, left ? 0.0 : kPi};
      placer.place(stack);
    }
  for (const AisleSpec& a : aisles) {
    const double x = rng.uniform(a.x0 + 0.5, std::max(a.x0 + 0.5, a.x1 - 0.5));
    const double side = rng.bernoulli(0.5) ? 1.0 : -1.0;
    const double face = a.y + side * 0.5 * a.width;
    if (rng.bernoulli(0.5)) {
      ObjectSpec p = make_object("person");
      p.pose = {x, face - side * 0.16, side > 0 ? kHalfPi : -kHalfPi};  // facing the rack
      placer.place({p});
    }
    if (rng.bernoulli(0.3)) {
      ObjectSpec r = make_object("amr");
      r.pose = {rng.uniform(a.x0 + 0.5, std::max(a.x0 + 0.5, a.x1 - 0.5)), face - side * 0.305,
                rng.bernoulli(0.5) ? 0.0 : kPi};
      placer.place({r});
    }
  }
}

void fill_racks(Placer& placer, HallBlock& b, const ContentParams& p, std::vector<AisleSpec>& out,
                core::Rng& rng) {
  const double aisle =
      rng.bernoulli(0.85) ? rng.uniform(p.aisle_min, 3.2) : rng.uniform(3.2, p.aisle_max);
  double a = 0, slack = 0;
  const std::vector<double> depths = rack_rows(b.y1 - b.y0, mm(aisle), a, slack);
  const int bays = static_cast<int>(std::floor((b.x1 - b.x0) / kBayLength));
  if (depths.empty() || bays < 1) return;
  // Floor left beside the rows becomes a staging strip along the lane when it is deep enough.
  const bool strip_below = rng.bernoulli(0.5);
  const double margin = slack >= 1.3 ? 0.0 : mm(rng.uniform(0, slack));
  double y = mm(strip_below && slack >= 1.3 ? b.y0 + slack : b.y0 + margin);
  const double rows_x = mm(b.x0 + rng.uniform(0, b.x1 - b.x0 - bays * kBayLength));
  std::vector<RackLine> lines;
  std::vector<AisleSpec> aisles;
  for (std::size_t i = 0; i < depths.size(); ++i) {
    // Rows line up; now and then one is a bay short, leaving floor at its end.
    double x0 = rows_x, x1 = rows_x + bays * kBayLength;
    if (bays > 2 && rng.bernoulli(0.25)) {
      if (rng.bernoulli(0.5))
        x0 += kBayLength;
      else
        x1 -= kBayLength;
    }
    for (double dy = 0.5 * kBayDepth; dy < depths[i]; dy += kBayDepth)
      lines.push_back({mm(y + dy), mm(x0), mm(x1)});
    y += depths[i];
    if (i + 1 < depths.size()) {
      aisles.push_back({b.x0, b.x1, mm(y + 0.5 * a), a});
      y += a;
    }
  }
  for (const AisleSpec& ai : aisles) {
    keep_corridor(placer, b, ai.y, p.corridor_clear);
    b.corridors_y.push_back(ai.y);
    b.corridor_width.push_back(ai.width);
  }
  for (const RackLine& l : lines)
    for (int k = 0; l.x_start + (k + 1) * kBayLength <= l.x_end + 1e-9; ++k) {
      ObjectSpec s = make_object("shelf");
      s.pose = {mm(l.x_start + (k + 0.5) * kBayLength), l.y, rng.bernoulli(0.5) ? 0.0 : kPi};
      placer.place({s});
    }
  if (slack >= 1.3) {
    Strip s;
    s.a0 = b.x0, s.a1 = b.x1;
    s.b0 = strip_below ? b.y0 : b.y1 - slack, s.b1 = strip_below ? b.y0 + slack : b.y1;
    s.at_lo = strip_below;
    fill_strip(placer, s, block_mix(BlockKind::kStaging), rng);
  }
  // The aisle a rack row faces: narrowed to the rows' extent for the coverage check.
  for (AisleSpec ai : aisles) {
    double lo = ai.x1, hi = ai.x0;
    for (const RackLine& l : lines)
      if (std::abs(std::abs(l.y - ai.y) - 0.5 * (ai.width + kBayDepth)) < 1e-6)
        lo = std::min(lo, l.x_start), hi = std::max(hi, l.x_end);
    ai.x0 = lo, ai.x1 = hi;
    out.push_back(ai);
  }
  rack_extras(placer, lines, aisles, rng);
}

// One corridor through the middle when the block is deep enough; strips either side of it.
void fill_strips(Placer& placer, HallBlock& b, const ContentParams& p, const GroupMix& mix,
                 core::Rng& rng) {
  Strip s;
  s.a0 = b.x0, s.a1 = b.x1;
  const double h = b.y1 - b.y0;
  if (h < 2 * p.corridor_clear + 2.0) {
    s.b0 = b.y0, s.b1 = b.y1, s.at_lo = rng.bernoulli(0.5);
    fill_strip(placer, s, mix, rng);
    return;
  }
  const double y = mm(b.y0 + 0.5 * h + rng.uniform(-0.15, 0.15) * h);
  keep_corridor(placer, b, y, p.corridor_clear);
  b.corridors_y.push_back(y);
  b.corridor_width.push_back(2 * p.corridor_clear);
  // Each side from the lane edge and from the corridor edge: deep sides get two rows of groups.
  for (const auto& [lo, hi] : {std::pair{b.y0, y - p.corridor_clear}, {y + p.corridor_clear, b.y1}})
    for (const bool at_lo : {true, false}) {
      s.b0 = lo, s.b1 = hi, s.at_lo = at_lo;
      fill_strip(placer, s, mix, rng);
    }
}

std::vector<ObjectSpec> yard_item(core::Rng& rng) {
  const double r = rng.uniform();
  if (r < 0.55)
    return goods_stack(static_cast<int>(rng.uniform() * kGoodsKinds) % kGoodsKinds, rng);
  if (r < 0.77) return carrier_stack(rng.bernoulli(0.5));
  if (r < 0.9) return {make_object("person")};
  return {make_object("amr")};
}

// Open floor with goods and carriers scattered at any angle; neighbours touch now and then.
void fill_yard(Placer& placer, HallBlock& b, const ContentParams& p, core::Rng& rng) {
  const double h = b.y1 - b.y0;
  const int corridors = std::max(1, static_cast<int>(std::lround(h / 8.0)));
  if (h >= 2 * p.corridor_clear + 2.0)
    for (int k = 0; k < corridors; ++k) {
      const double y = mm(b.y0 + h * (k + 0.5) / corridors);
      keep_corridor(placer, b, y, p.corridor_clear);
      b.corridors_y.push_back(y);
      b.corridor_width.push_back(2 * p.corridor_clear);
    }
  const int attempts = static_cast<int>((b.x1 - b.x0) * h * 0.5);
  for (int i = 0; i < attempts; ++i) {
    std::vector<ObjectSpec> item = yard_item(rng);
    const double yaw = rng.bernoulli(0.6) ? (static_cast<int>(rng.uniform() * 4) % 4) * kHalfPi
                                          : rng.uniform(-kPi, kPi);
    item[0].pose = {rng.uniform(b.x0, b.x1), rng.uniform(b.y0, b.y1), core::normalize_angle(yaw)};
    if (!placer.place(item) || item[0].prefab == "person" || !rng.bernoulli(0.5)) continue;
    // A neighbour touching it along its x axis.
    const ObjectSpec& placed = placer.objects()[placer.objects().size() - item.size()];
    std::vector<ObjectSpec> next = item[0].prefab == "forklift" || item[0].prefab == "pallet_jack"
                                       ? item
                                       : goods_stack(static_cast<int>(rng.uniform() * 2), rng);
    const double step =
        0.5 * (prefab_extent(placed.prefab).x() + prefab_extent(next[0].prefab).x());
    const double d = item[0].prefab == "forklift" ? 0 : step;
    if (d == 0) continue;
    next[0].pose = {placed.pose.x + d * std::cos(placed.pose.yaw),
                    placed.pose.y + d * std::sin(placed.pose.yaw), placed.pose.yaw};
    for (auto& o : next)
      if (!o.on.empty()) o.on = "#0";
    placer.place(next);
  }
}

}  // namespace

void fill_wall_bands(Placer& placer, const HallLayout& layout, const GroupMix& mix,
                     core::Rng& rng) {
  const double W = layout.size_x, H = layout.size_y, half = 0.5 * layout.lane_width;
  struct Side {
    core::Vec2 origin, u;
    double length, depth;
  };
  const Side sides[] = {
      {{0, 0}, {1, 0}, W, layout.lane_y.front() - half},
      {{W, H}, {-1, 0}, W, H - layout.lane_y.back() - half},
      {{0, H}, {0, -1}, H, layout.lane_x.front() - half},
      {{W, 0}, {0, 1}, H, W - layout.lane_x.back() - half},
  };
  for (const Side& side : sides) {
    if (side.depth < 0.7) continue;
    Strip s;
    s.origin = side.origin, s.u = side.u;
    s.a0 = 0, s.a1 = side.length, s.b0 = 0, s.b1 = side.depth, s.at_lo = true;
    fill_strip(placer, s, mix, rng);
  }
}

void fill_block(Placer& placer, HallBlock& block, const ContentParams& params,
                std::vector<AisleSpec>& aisles, core::Rng& rng) {
  switch (block.kind) {
    case BlockKind::kRacks:
      fill_racks(placer, block, params, aisles, rng);
      break;
    case BlockKind::kStaging:
    case BlockKind::kWorkshop:
      fill_strips(placer, block, params, block_mix(block.kind), rng);
      break;
    case BlockKind::kYard:
      fill_yard(placer, block, params, rng);
      break;
  }
}

}  // namespace ctxmap::sim
