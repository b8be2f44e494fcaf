#include "ctxmap/fusion/fusion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>
#include <unordered_map>

#include "ctxmap/core/error.hpp"
#include "ctxmap/core/polygon.hpp"

namespace ctxmap::fusion {
namespace {

using association::cell_key;
using association::cell_x;
using association::cell_y;

// Strict weak order of the tie rule without the cell: more views first, then the smaller
// instance id.
bool preferred(const ObjectLabel& a, const ObjectLabel& b) {
  if (a.views != b.views) return a.views > b.views;
  return a.instance < b.instance;
}

int hits_in(const ObjectLabel& o, std::int64_t key) {
  const auto it = std::lower_bound(o.cell_hits.begin(), o.cell_hits.end(), key,
                                   [](const auto& e, std::int64_t k) { return e.first < k; });
  return it != o.cell_hits.end() && it->first == key ? it->second : 0;
}

// The tie rule at one cell: with kShare the larger hits / views first (compared as cross
// products, exact in integers), then `preferred`.
bool preferred_at(const ObjectLabel& a, const ObjectLabel& b, std::int64_t key, CellOwner owner) {
  if (owner == CellOwner::kShare) {
    const long long share_a = static_cast<long long>(hits_in(a, key)) * std::max(b.views, 1);
    const long long share_b = static_cast<long long>(hits_in(b, key)) * std::max(a.views, 1);
    if (share_a != share_b) return share_a > share_b;
  }
  return preferred(a, b);
}

// Distance from p to the square of cell (cx, cy); 0 inside it.
double distance_to_cell(const core::Vec2& p, int cx, int cy, double res) {
  const double dx = std::max({cx * res - p.x(), 0.0, p.x() - (cx + 1) * res});
  const double dy = std::max({cy * res - p.y(), 0.0, p.y() - (cy + 1) * res});
  return std::hypot(dx, dy);
}

}  // namespace

CellOwner parse_cell_owner(const std::string& name) {
  if (name == "views") return CellOwner::kViews;
  if (name == "share") return CellOwner::kShare;
  throw core::Error("fusion: cell_owner must be views or share, not '" + name + "'");
}

std::vector<SemanticPoint> fuse(const std::vector<core::Vec2>& gm_points,
                                const std::vector<ObjectLabel>& objects, double resolution,
                                int tolerance_cells, CellOwner cell_owner) {
  if (!(resolution > 0.0)) throw core::Error("fusion: resolution must be positive");
  if (tolerance_cells < 0) throw core::Error("fusion: tolerance_cells must be >= 0");
  // Each cell keeps only its preferred object: the tie rule is a total order, so deciding per
  // cell up front gives the same answer as deciding per point and keeps the lookup O(1).
  std::unordered_map<std::int64_t, int> owner;
  for (std::size_t i = 0; i < objects.size(); ++i)
    for (const std::int64_t key : objects[i].footprint) {
      auto [it, inserted] = owner.try_emplace(key, static_cast<int>(i));
      if (!inserted &&
          preferred_at(objects[i], objects[static_cast<std::size_t>(it->second)], key, cell_owner))
        it->second = static_cast<int>(i);
    }

  std::vector<SemanticPoint> out;
  out.reserve(gm_points.size());
  for (const core::Vec2& p : gm_points) {
    SemanticPoint sp;
    sp.p = p;
    const int cx = static_cast<int>(std::floor(p.x() / resolution));
    const int cy = static_cast<int>(std::floor(p.y() / resolution));
    int best = -1;
    if (auto it = owner.find(cell_key(cx, cy)); it != owner.end()) {
      best = it->second;
    } else if (tolerance_cells > 0 && !owner.empty()) {
      double best_d = std::numeric_limits<double>::infinity();
      for (int dy = -tolerance_cells; dy <= tolerance_cells; ++dy)
        for (int dx = -tolerance_cells; dx <= tolerance_cells; ++dx) {
          auto it = owner.find(cell_key(cx + dx, cy + dy));
          if (it == owner.end()) continue;
          const double d = distance_to_cell(p, cx + dx, cy + dy, resolution);
          // Distances equal up to rounding (cells mirrored about the point) are a tie.
          const double eps = 1e-9 * resolution;
          if (best < 0 || d < best_d - eps ||
              (d <= best_d + eps && preferred(objects[static_cast<std::size_t>(it->second)],
                                              objects[static_cast<std::size_t>(best)]))) {
            best = it->second;
            best_d = d;
          }
        }
    }
    if (best >= 0) {
      const ObjectLabel& o = objects[static_cast<std::size_t>(best)];
      sp.class_name = o.class_name;
      sp.instance = o.instance;
      sp.movability = o.movability;
    }
    out.push_back(std::move(sp));
  }
  return out;
}

std::vector<ObjectSummary> summarize_objects(const std::vector<SemanticPoint>& points,
                                             const std::vector<ObjectLabel>& objects,
                                             double resolution) {
  std::unordered_map<int, std::vector<core::Vec2>> by_instance;
  for (const SemanticPoint& p : points)
    if (p.instance != 0) by_instance[p.instance].push_back(p.p);
  std::vector<ObjectSummary> out;
  out.reserve(objects.size());
  for (const ObjectLabel& o : objects) {
    ObjectSummary s;
    s.instance = o.instance;
    s.class_name = o.class_name;
    s.movability = o.movability;
    s.explanation = o.explanation;
    s.views = o.views;
    std::vector<core::Vec2> pts;
    if (auto it = by_instance.find(o.instance); it != by_instance.end()) pts = it->second;
    s.points = static_cast<int>(pts.size());
    if (pts.empty())
      for (const std::int64_t key : o.footprint)
        pts.emplace_back((cell_x(key) + 0.5) * resolution, (cell_y(key) + 0.5) * resolution);
    if (!pts.empty()) {
      core::Vec2 sum = core::Vec2::Zero();
      for (const core::Vec2& q : pts) sum += q;
      s.centroid = sum / static_cast<double>(pts.size());
      s.footprint_polygon = core::convex_hull(pts);
      s.box = core::min_area_box(pts);
    }
    out.push_back(std::move(s));
  }
  return out;
}

Rgb class_color(const std::string& class_name) {
  if (class_name == kUnlabeled) return {110, 110, 110};
  // 20 saturated colours that read on a white map (tab10 plus darker or stronger extras; pure
  // red is left to the figures' "wrong object" boxes).
  static constexpr Rgb kPalette[] = {
      {31, 119, 180},  {255, 127, 14},  {44, 160, 44},  {214, 39, 40},  {148, 103, 189},
      {140, 86, 75},   {227, 119, 194}, {188, 189, 34}, {23, 190, 207}, {0, 0, 128},
      {255, 215, 0},   {0, 128, 128},   {128, 0, 0},    {170, 110, 40}, {240, 50, 230},
      {100, 100, 255}, {160, 220, 40},  {0, 160, 255},  {0, 90, 50},    {120, 40, 140}};
  // FNV-1a with a salt chosen so the ontology's and demo scenes' classes (shelf, charging
  // station, transfer station, conveyor, barrier, pallet, box, container, pallet jack, forklift,
  // tool cabinet, amr, person, wall, human) all get different colours.
  std::uint32_t h = 2166136261u;
  auto feed = [&](std::string_view s) {
    for (unsigned char c : s) {
      h ^= c;
      h *= 16777619u;
    }
  };
  feed("ctxmap373:");
  feed(class_name);
  return kPalette[h % std::size(kPalette)];
}

}  // namespace ctxmap::fusion
