#include "ctxmap/association/clustering.hpp"

#include <algorithm>
#include <cstdint>
#include <map>
#include <numeric>
#include <unordered_map>
#include <utility>

#include "ctxmap/association/footprint.hpp"

namespace ctxmap::association {
namespace {

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n), rank_(n, 0) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  int find(int x) {
    int root = x;
    while (parent_[root] != root) root = parent_[root];
    while (parent_[x] != root) x = std::exchange(parent_[x], root);
    return root;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (rank_[a] < rank_[b]) std::swap(a, b);
    parent_[b] = a;
    if (rank_[a] == rank_[b]) ++rank_[a];
  }

 private:
  std::vector<int> parent_;
  std::vector<int> rank_;
};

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

}  // namespace

std::vector<Cluster> cluster_observations(std::vector<Observation>& observations,
                                          const ClusteringConfig& config) {
  const int n = static_cast<int>(observations.size());
  std::vector<int> active;
  for (int i = 0; i < n; ++i) {
    Observation& o = observations[i];
    o.footprint = make_footprint(o.points, config.resolution, config.dilation_cells);
    if (enough_points(o, config.min_points)) active.push_back(i);
  }

  // Cell -> observations covering it: the only candidates worth an IoU are those sharing a cell.
  std::unordered_map<std::int64_t, std::vector<int>> index;
  std::size_t total_cells = 0;
  for (int i : active) total_cells += observations[i].footprint.size();
  // Sized up front: rehashing a table of this many lists dominated the cost at large N.
  index.reserve(total_cells);
  for (int i : active)
    for (std::int64_t key : observations[i].footprint) index[key].push_back(i);

  UnionFind sets(static_cast<std::size_t>(n));
  // last_visitor[j] == i marks j as already considered for i, so each pair is compared once
  // however many cells the two share.
  std::vector<int> last_visitor(static_cast<std::size_t>(n), -1);
  for (int i : active) {
    for (std::int64_t key : observations[i].footprint) {
      for (int j : index[key]) {
        if (j <= i || last_visitor[j] == i) continue;
        last_visitor[j] = i;
        // Already connected through others: the IoU cannot change the components.
        if (sets.find(i) == sets.find(j)) continue;
        if (footprint_iou(observations[i].footprint, observations[j].footprint) >
            config.iou_threshold)
          sets.unite(i, j);
      }
    }
  }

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

}  // namespace ctxmap::association
