#include "ctxmap/sim/route_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <queue>

namespace ctxmap::sim {
namespace {

using core::Vec2;

class LaneGraph {
 public:
  LaneGraph(const HallLayout& layout, double clear) : layout_(layout), clear_(clear) {}

  int node(const Vec2& p) {
    const auto key = std::make_pair(std::lround(p.x() * 1000), std::lround(p.y() * 1000));
    if (const auto it = ids_.find(key); it != ids_.end()) return it->second;
    ids_[key] = static_cast<int>(points_.size());
    points_.push_back(p);
    adj_.emplace_back();
    return static_cast<int>(points_.size()) - 1;
  }
  // Connects two points when the robot can drive between them and turn at both ends.
  void connect(const Vec2& a, const Vec2& b) {
    Box2 swept =
        Box2::axis_aligned(std::min(a.x(), b.x()) - clear_, std::min(a.y(), b.y()) - clear_,
                           std::max(a.x(), b.x()) + clear_, std::max(a.y(), b.y()) + clear_);
    if (layout_.is_blocked(swept)) return;
    const int i = node(a), j = node(b);
    const double d = (a - b).norm();
    adj_[i].push_back({j, d});
    adj_[j].push_back({i, d});
  }
  bool has(const Vec2& p) const {
    return ids_.count({std::lround(p.x() * 1000), std::lround(p.y() * 1000)}) > 0;
  }
  const Vec2& point(int i) const { return points_[i]; }

  // Shortest paths from `from`: distance and predecessor per node.
  void dijkstra(int from, std::vector<double>& dist, std::vector<int>& prev) const {
    dist.assign(points_.size(), std::numeric_limits<double>::infinity());
    prev.assign(points_.size(), -1);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    dist[from] = 0;
    queue.push({0, from});
    while (!queue.empty()) {
      const auto [d, i] = queue.top();
      queue.pop();
      if (d > dist[i]) continue;
      for (const auto& [j, w] : adj_[i])
        if (d + w < dist[j]) dist[j] = d + w, prev[j] = i, queue.push({dist[j], j});
    }
  }

 private:
  const HallLayout& layout_;
  double clear_;
  std::map<std::pair<long, long>, int> ids_;
  std::vector<Vec2> points_;
  std::vector<std::vector<std::pair<int, double>>> adj_;
};

void connect_sorted(LaneGraph& g, std::vector<Vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  for (std::size_t k = 1; k < pts.size(); ++k)
    if ((pts[k] - pts[k - 1]).norm() > 1e-6) g.connect(pts[k - 1], pts[k]);
}

void build(LaneGraph& g, const HallLayout& layout) {
  const int nbx = static_cast<int>(layout.lane_x.size());
  for (int i = 0; i < nbx; ++i) {
    std::vector<Vec2> pts;
    for (double y : layout.lane_y) pts.emplace_back(layout.lane_x[i], y);
    for (const HallBlock& b : layout.blocks)
      if (b.ix == i || b.ix + 1 == i)
        for (double y : b.corridors_y) pts.emplace_back(layout.lane_x[i], y);
    connect_sorted(g, pts);
  }
  for (double y : layout.lane_y) {
    std::vector<Vec2> pts;
    for (double x : layout.lane_x) pts.emplace_back(x, y);
    connect_sorted(g, pts);
  }
  for (const HallBlock& b : layout.blocks)
    for (double y : b.corridors_y)
      g.connect({layout.lane_x[b.ix], y}, {layout.lane_x[b.ix + 1], y});
}

class Tour {
 public:
  Tour(const LaneGraph& g, int start) : g_(g), current_(start) { nodes_.push_back(start); }
  double distance_to(int target) const {
    std::vector<double> dist;
    std::vector<int> prev;
    g_.dijkstra(current_, dist, prev);
    return dist[target];
  }
  void go(int target) {
    std::vector<double> dist;
    std::vector<int> prev;
    g_.dijkstra(current_, dist, prev);
    if (!std::isfinite(dist[target])) return;  // unreachable: skipped
    std::vector<int> path;
    for (int n = target; n != current_; n = prev[n]) path.push_back(n);
    nodes_.insert(nodes_.end(), path.rbegin(), path.rend());
    current_ = target;
  }
  const std::vector<int>& nodes() const { return nodes_; }

 private:
  const LaneGraph& g_;
  int current_;
  std::vector<int> nodes_;
};

void serpentine(Tour& tour, LaneGraph& g, const HallLayout& layout, const HallBlock& b) {
  const double xl = layout.lane_x[b.ix], xr = layout.lane_x[b.ix + 1];
  std::vector<double> ys = b.corridors_y;
  std::sort(ys.begin(), ys.end());
  // Start at whichever corridor end is nearest along the lanes.
  double best = std::numeric_limits<double>::infinity();
  bool from_top = false, from_right = false;
  for (const bool top : {false, true})
    for (const bool right : {false, true}) {
      const double d = tour.distance_to(g.node({right ? xr : xl, top ? ys.back() : ys.front()}));
      if (d < best) best = d, from_top = top, from_right = right;
    }
  if (from_top) std::reverse(ys.begin(), ys.end());
  bool right = from_right;
  for (double y : ys) {
    tour.go(g.node({right ? xr : xl, y}));
    tour.go(g.node({right ? xl : xr, y}));
    right = !right;
  }
}

std::vector<Vec2> simplify(const std::vector<Vec2>& pts) {
  std::vector<Vec2> out;
  for (const Vec2& p : pts) {
    if (!out.empty() && (out.back() - p).norm() < 1e-9) continue;
    if (out.size() >= 2) {
      const Vec2 d1 = out.back() - out[out.size() - 2], d2 = p - out.back();
      if (std::abs(d1.x() * d2.y() - d1.y() * d2.x()) < 1e-9 && d1.dot(d2) > 0)
        out.back() = p;
      else
        out.push_back(p);
    } else {
      out.push_back(p);
    }
  }
  return out;
}

}  // namespace

RoutePlan plan_route(const HallLayout& layout, double turn_clear) {
  LaneGraph g(layout, turn_clear);
  build(g, layout);
  int start = -1;
  for (double y : layout.lane_y) {
    for (double x : layout.lane_x)
      if (g.has({x, y})) {
        start = g.node({x, y});
        break;
      }
    if (start >= 0) break;
  }
  Tour tour(g, start);
  const int nbx = static_cast<int>(layout.lane_x.size()) - 1;
  const int nby = static_cast<int>(layout.lane_y.size()) - 1;
  bool any = false;
  for (int iy = 0; iy < nby; ++iy)
    for (int k = 0; k < nbx; ++k) {
      const int ix = iy % 2 == 0 ? k : nbx - 1 - k;
      for (const HallBlock& b : layout.blocks)
        if (b.ix == ix && b.iy == iy && !b.corridors_y.empty()) {
          serpentine(tour, g, layout, b);
          any = true;
        }
    }
  if (!any) {  // no corridors: a lap of the outer lanes
    for (const auto& [x, y] : {std::pair{layout.lane_x.back(), layout.lane_y.front()},
                               {layout.lane_x.back(), layout.lane_y.back()},
                               {layout.lane_x.front(), layout.lane_y.back()}})
      if (g.has({x, y})) tour.go(g.node({x, y}));
  }
  // Back to the start and once more along the first leg: the loop closes over known ground.
  const std::vector<int> first = tour.nodes();
  tour.go(start);
  if (first.size() > 1) tour.go(first[1]);
  std::vector<Vec2> pts;
  for (int n : tour.nodes()) pts.push_back(g.point(n));
  RoutePlan plan;
  plan.points = simplify(pts);
  for (std::size_t k = 1; k < plan.points.size(); ++k)
    plan.length += (plan.points[k] - plan.points[k - 1]).norm();
  return plan;
}

}  // namespace ctxmap::sim
