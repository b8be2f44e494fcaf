#include "ctxmap/association/clustering.hpp"

#include <algorithm>
#include <cstdint>
#include <map>
#include <numeric>
#include <unordered_map>
#include <utility>

#include "ctxmap/association/footprint.hpp"
#include "ctxmap/association/stray_points.hpp"
#include "ctxmap/core/union_find.hpp"

namespace ctxmap::association {
namespace {

using core::UnionFind;

// Turns groups of observation indices into ordered, numbered clusters.
std::vector<Cluster> build_clusters(const std::vector<Observation>& observations,
                                    std::vector<std::vector<int>> groups) {
  for (auto& g : groups) {
    std::sort(g.begin(), g.end(),
              [&](int a, int b) { return observations[a].id < observations[b].id; });
  }
  std::sort(groups.begin(), groups.end(), [&](const auto& a, const auto& b) {
    return observations[a.front()].id < observations[b.front()].id;
  });
  std::vector<Cluster> clusters;
  clusters.reserve(groups.size());
  for (const auto& g : groups) {
    Cluster c;
    c.id = static_cast<int>(clusters.size()) + 1;
    std::map<int, std::size_t> votes;  // ordered, so ties go to the smaller instance
    for (int idx : g) {
      const Observation& o = observations[idx];
      c.observations.push_back(o.id);
      c.footprint = footprint_union(c.footprint, o.footprint);
      if (o.gt_instance >= 0) votes[o.gt_instance] += o.points.size();
    }
    std::size_t best = 0;
    for (const auto& [instance, points] : votes) {
      if (points > best) {
        best = points;
        c.gt_instance = instance;
      }
    }
    clusters.push_back(std::move(c));
  }
  return clusters;
}

bool enough_points(const Observation& o, int min_points) {
  return static_cast<std::int64_t>(o.points.size()) >= min_points;
}

// Step 2 of cluster_observations: merges the groups of `sets` over the regions of `active`.
// `index`: cell -> observations whose region holds it.
void merge_by_overlap(const std::vector<Observation>& observations, const std::vector<int>& active,
                      const std::unordered_map<std::int64_t, std::vector<int>>& index,
                      UnionFind& sets, double threshold) {
  // One entry per current group, keyed by its union-find root.
  std::unordered_map<int, Footprint> region_of;
  for (int i : active) {
    Footprint& r = region_of[sets.find(i)];
    r = footprint_union(r, observations[i].region);
  }
  for (bool merged = true; merged;) {
    merged = false;
    std::vector<int> order;
    for (const auto& [root, cells] : region_of) order.push_back(root);
    // Smallest first (ties: smaller root), so fragments find their object before objects merge.
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return std::pair(region_of[a].size(), a) < std::pair(region_of[b].size(), b);
    });
    std::unordered_map<int, std::size_t> shared;
    std::vector<int> seen_here;
    for (int a : order) {
      const auto it = region_of.find(a);
      if (it == region_of.end() || it->second.empty()) continue;  // merged away this pass
      shared.clear();
      for (std::int64_t key : it->second) {
        // The observations holding the cell, mapped to their current groups; a cell counts once
        // per group. Consecutive duplicates are the common case (members listed together).
        const auto cell = index.find(key);
        if (cell == index.end()) continue;
        seen_here.clear();
        for (int j : cell->second) {
          const int root = static_cast<int>(sets.find(j));
          if (root == a || std::find(seen_here.begin(), seen_here.end(), root) != seen_here.end())
            continue;
          seen_here.push_back(root);
          ++shared[root];
        }
      }
      int best = -1;
      double best_overlap = threshold;  // to beat: more than the threshold
      for (const auto& [b, count] : shared) {
        const double smaller =
            static_cast<double>(std::min(it->second.size(), region_of[b].size()));
        const double overlap = static_cast<double>(count) / smaller;
        if (overlap > best_overlap || (best >= 0 && overlap == best_overlap && b < best))
          best = b, best_overlap = overlap;
      }
      if (best < 0) continue;
      Footprint joined = footprint_union(region_of[best], it->second);
      region_of.erase(a);
      region_of.erase(best);
      sets.unite(a, best);
      region_of[sets.find(a)] = std::move(joined);
      merged = true;
    }
  }
}

// True when the union of the two footprints is object-sized and the laser never saw the floor
// free between them.
bool free_space_consistent(const Footprint& a, const Footprint& b, const FreeSpaceGrid& grid,
                           const ClusteringConfig& config) {
  const Footprint both = footprint_union(a, b);
  if (!fits_rectangle(both, config.resolution, config.max_object_width, config.max_object_length))
    return false;
  const std::vector<core::Vec2> hull = cell_hull(both);
  const double res = config.resolution;
  std::size_t inside = 0, free = 0;
  for (std::int64_t key : hull_cells(both, hull)) {
    if (std::binary_search(both.begin(), both.end(), key)) continue;
    ++inside;
    free += grid.is_free(core::Vec2((cell_x(key) + 0.5) * res, (cell_y(key) + 0.5) * res));
  }
  return static_cast<double>(free) <= config.max_free_fraction * static_cast<double>(inside);
}

// Step 3 of cluster_observations.
void merge_by_free_space(const std::vector<Observation>& observations,
                         const std::vector<int>& active, UnionFind& sets, const FreeSpaceGrid& grid,
                         const ClusteringConfig& config) {
  struct Group {
    int root = 0;
    Footprint cells;
    int x0 = 0, x1 = 0, y0 = 0, y1 = 0;
    bool gone = false;
  };
  const double reach = (config.max_object_width + config.max_object_length) / config.resolution;
  for (bool merged = true; merged;) {
    merged = false;
    std::unordered_map<int, Footprint> cells_of;
    for (int i : active) {
      Footprint& f = cells_of[sets.find(i)];
      f = footprint_union(f, observations[i].footprint);
    }
    std::vector<Group> groups;
    for (auto& [root, cells] : cells_of) {
      if (cells.empty()) continue;
      Group g;
      g.root = root;
      g.cells = std::move(cells);
      g.x0 = g.x1 = cell_x(g.cells.front());
      g.y0 = g.y1 = cell_y(g.cells.front());
      for (std::int64_t key : g.cells) {
        g.x0 = std::min(g.x0, cell_x(key)), g.x1 = std::max(g.x1, cell_x(key));
        g.y0 = std::min(g.y0, cell_y(key)), g.y1 = std::max(g.y1, cell_y(key));
      }
      groups.push_back(std::move(g));
    }
    std::sort(groups.begin(), groups.end(), [](const Group& a, const Group& b) {
      return std::pair(a.cells.size(), a.root) < std::pair(b.cells.size(), b.root);
    });
    for (std::size_t a = 0; a < groups.size(); ++a) {
      Group& ga = groups[a];
      if (ga.gone) continue;
      for (std::size_t b = 0; b < groups.size(); ++b) {
        Group& gb = groups[b];
        if (b == a || gb.gone) continue;
        // A rectangle of w x l spans at most w + l along either axis.
        if (std::max(ga.x1, gb.x1) - std::min(ga.x0, gb.x0) > reach ||
            std::max(ga.y1, gb.y1) - std::min(ga.y0, gb.y0) > reach)
          continue;
        if (!free_space_consistent(ga.cells, gb.cells, grid, config)) continue;
        sets.unite(ga.root, gb.root);
        gb.cells = footprint_union(gb.cells, ga.cells);
        gb.x0 = std::min(gb.x0, ga.x0), gb.x1 = std::max(gb.x1, ga.x1);
        gb.y0 = std::min(gb.y0, ga.y0), gb.y1 = std::max(gb.y1, ga.y1);
        gb.root = static_cast<int>(sets.find(gb.root));
        ga.gone = true;
        merged = true;
        break;
      }
    }
  }
}

}  // namespace

std::vector<Cluster> cluster_observations(std::vector<Observation>& observations,
                                          const ClusteringConfig& config,
                                          const FreeSpaceGrid* free_space) {
  const int n = static_cast<int>(observations.size());
  std::vector<int> active;
  for (int i = 0; i < n; ++i) {
    Observation& o = observations[i];
    o.points =
        drop_stray_points(o.points, config.stray_gap, config.stray_keep, config.max_object_length);
    o.footprint = make_footprint(o.points, config.resolution, config.dilation_cells);
    o.region =
        make_region(o.footprint, o.points, o.viewpoint, config.occluded_depth, config.resolution);
    if (enough_points(o, config.min_points)) active.push_back(i);
  }

  // Cell -> observations covering it: the only candidates worth an IoU are those sharing a cell.
  std::unordered_map<std::int64_t, std::vector<int>> index;
  std::size_t total_cells = 0;
  for (int i : active) total_cells += observations[i].region.size();
  // Sized up front: rehashing a table of this many lists dominated the cost at large N.
  index.reserve(total_cells);
  for (int i : active)
    for (std::int64_t key : observations[i].region) index[key].push_back(i);

  UnionFind sets(static_cast<std::size_t>(n));
  // last_visitor[j] == i marks j as already considered for i, so each pair is compared once
  // however many cells the two share.
  std::vector<int> last_visitor(static_cast<std::size_t>(n), -1);
  for (int i : active) {
    for (std::int64_t key : observations[i].region) {
      for (int j : index[key]) {
        if (j <= i || last_visitor[j] == i) continue;
        last_visitor[j] = i;
        // Already connected through others: the IoU cannot change the components.
        if (sets.find(i) == sets.find(j)) continue;
        if (footprint_iou(observations[i].region, observations[j].region) > config.iou_threshold)
          sets.unite(i, j);
      }
    }
  }
  if (config.merge_overlap < 1.0)
    merge_by_overlap(observations, active, index, sets, config.merge_overlap);
  if (free_space && config.max_object_width > 0 && config.max_object_length > 0)
    merge_by_free_space(observations, active, sets, *free_space, config);

  std::unordered_map<int, std::size_t> group_of_root;
  std::vector<std::vector<int>> groups;
  for (int i : active) {
    const auto [it, inserted] = group_of_root.try_emplace(sets.find(i), groups.size());
    if (inserted) groups.emplace_back();
    groups[it->second].push_back(i);
  }
  return build_clusters(observations, std::move(groups));
}

std::vector<Cluster> oracle_clusters(const std::vector<Observation>& observations, int min_points) {
  std::unordered_map<int, std::size_t> group_of_instance;
  std::vector<std::vector<int>> groups;
  for (int i = 0; i < static_cast<int>(observations.size()); ++i) {
    const Observation& o = observations[i];
    if (o.gt_instance <= 0 || !enough_points(o, min_points)) continue;
    const auto [it, inserted] = group_of_instance.try_emplace(o.gt_instance, groups.size());
    if (inserted) groups.emplace_back();
    groups[it->second].push_back(i);
  }
  return build_clusters(observations, std::move(groups));
}

std::vector<Cluster> oracle_clusters(std::vector<Observation>& observations,
                                     const ClusteringConfig& config) {
  for (auto& o : observations) {
    o.points =
        drop_stray_points(o.points, config.stray_gap, config.stray_keep, config.max_object_length);
    o.footprint = make_footprint(o.points, config.resolution, config.dilation_cells);
  }
  return oracle_clusters(observations, config.min_points);
}

}  // namespace ctxmap::association
