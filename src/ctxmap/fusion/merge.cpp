#include "ctxmap/fusion/merge.hpp"

#include <algorithm>
#include <iterator>
#include <map>
#include <set>
#include <unordered_map>

#include "ctxmap/association/footprint.hpp"
#include "ctxmap/association/observation.hpp"
#include "ctxmap/core/semantics.hpp"
#include "ctxmap/core/union_find.hpp"

namespace ctxmap::fusion {

namespace {

bool named_alike(const ObjectLabel& a, const ObjectLabel& b, const SameClass& same_class) {
  return a.class_name != core::kUnknownClass && same_class(a.class_name, b.class_name);
}

std::vector<std::pair<std::int64_t, int>> add_cell_hits(
    const std::vector<std::pair<std::int64_t, int>>& a,
    const std::vector<std::pair<std::int64_t, int>>& b) {
  std::vector<std::pair<std::int64_t, int>> out;
  out.reserve(a.size() + b.size());
  std::size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    if (j == b.size() || (i < a.size() && a[i].first < b[j].first)) {
      out.push_back(a[i++]);
    } else if (i == a.size() || b[j].first < a[i].first) {
      out.push_back(b[j++]);
    } else {
      out.emplace_back(a[i].first, a[i].second + b[j].second);
      ++i, ++j;
    }
  }
  return out;
}

// Each set of `sets` becomes one object: the smallest instance id, the views and cell hits added
// up, the footprints united; ordered by instance.
std::vector<ObjectLabel> join_sets(const std::vector<ObjectLabel>& objects, core::UnionFind& sets) {
  std::map<std::size_t, ObjectLabel> merged;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    auto [it, fresh] = merged.try_emplace(sets.find(i), objects[i]);
    if (fresh) continue;
    ObjectLabel& m = it->second;
    m.instance = std::min(m.instance, objects[i].instance);
    m.views += objects[i].views;
    m.footprint = association::footprint_union(m.footprint, objects[i].footprint);
    m.cell_hits = add_cell_hits(m.cell_hits, objects[i].cell_hits);
  }
  std::vector<ObjectLabel> out;
  for (auto& [root, o] : merged) out.push_back(std::move(o));
  std::sort(out.begin(), out.end(),
            [](const auto& a, const auto& b) { return a.instance < b.instance; });
  return out;
}

// A pair of objects that may join, with the strength of the evidence for it.
struct Candidate {
  std::size_t a = 0, b = 0;
  double share = 1.0;  // frames in a common mask / frames with both observed
  int together = 0;    // frames in a common mask
};

// Joins the candidates, strongest first, each while the joined footprint stays object-sized.
std::vector<ObjectLabel> join_candidates(const std::vector<ObjectLabel>& objects,
                                         std::vector<Candidate> candidates,
                                         const MergeLimits& limits) {
  std::sort(candidates.begin(), candidates.end(), [&](const Candidate& x, const Candidate& y) {
    if (x.share != y.share) return x.share > y.share;
    if (x.together != y.together) return x.together > y.together;
    return std::pair(objects[x.a].instance, objects[x.b].instance) <
           std::pair(objects[y.a].instance, objects[y.b].instance);
  });
  const bool limited = limits.max_width > 0 && limits.max_length > 0;
  core::UnionFind sets(objects.size());
  // The footprints of the sets joined so far, by root; a root not here is an object alone.
  std::map<std::size_t, association::Footprint> footprint_of;
  const auto footprint = [&](std::size_t root) -> const association::Footprint& {
    const auto it = footprint_of.find(root);
    return it != footprint_of.end() ? it->second : objects[root].footprint;
  };
  for (const Candidate& c : candidates) {
    const std::size_t ra = sets.find(c.a), rb = sets.find(c.b);
    if (ra == rb) continue;
    association::Footprint both = association::footprint_union(footprint(ra), footprint(rb));
    if (limited &&
        !association::fits_rectangle(both, limits.resolution, limits.max_width, limits.max_length))
      continue;
    footprint_of.erase(ra);
    footprint_of.erase(rb);
    sets.unite(ra, rb);
    footprint_of[sets.find(ra)] = std::move(both);
  }
  return join_sets(objects, sets);
}

std::size_t count_common(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> common;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(common));
  return common.size();
}

}  // namespace

std::vector<ObjectLabel> merge_pieces(const std::vector<ObjectLabel>& objects,
                                      const std::vector<std::vector<std::pair<int, int>>>& masks_of,
                                      const std::vector<std::vector<int>>& frames_of,
                                      const SameClass& same_class, const MergeLimits& limits) {
  std::map<std::pair<int, int>, std::vector<std::size_t>> holders;
  for (std::size_t i = 0; i < objects.size() && i < masks_of.size(); ++i)
    for (const auto& frame_mask : masks_of[i]) holders[frame_mask].push_back(i);
  // Per pair named alike: the frames in which they held pieces of one mask.
  std::map<std::pair<std::size_t, std::size_t>, std::set<int>> together;
  for (const auto& [frame_mask, held_by] : holders)
    for (std::size_t a : held_by)
      for (std::size_t b : held_by)
        if (a < b && named_alike(objects[a], objects[b], same_class))
          together[{a, b}].insert(frame_mask.first);
  std::vector<Candidate> candidates;
  for (const auto& [pair, frames] : together) {
    const auto [a, b] = pair;
    const std::size_t both_seen = a < frames_of.size() && b < frames_of.size()
                                      ? count_common(frames_of[a], frames_of[b])
                                      : frames.size();
    // Frames in a common mask are frames with both observed; max() guards inconsistent input.
    const double share = static_cast<double>(frames.size()) /
                         static_cast<double>(std::max(both_seen, frames.size()));
    if (share >= limits.pieces_share)
      candidates.push_back({a, b, share, static_cast<int>(frames.size())});
  }
  return join_candidates(objects, std::move(candidates), limits);
}

std::vector<ObjectLabel> merge_alike(std::vector<ObjectLabel> objects, int reach,
                                     const SameClass& same_class, const MergeLimits& limits) {
  if (reach < 0 || objects.size() < 2) return objects;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> owners;
  for (std::size_t i = 0; i < objects.size(); ++i)
    for (auto key : objects[i].footprint) owners[key].push_back(i);
  std::set<std::pair<std::size_t, std::size_t>> near;
  for (std::size_t i = 0; i < objects.size(); ++i)
    for (auto key : objects[i].footprint)
      for (int dx = -reach; dx <= reach; ++dx)
        for (int dy = -reach; dy <= reach; ++dy) {
          const auto it = owners.find(
              association::cell_key(association::cell_x(key) + dx, association::cell_y(key) + dy));
          if (it == owners.end()) continue;
          for (std::size_t j : it->second)
            if (i < j && named_alike(objects[i], objects[j], same_class)) near.emplace(i, j);
        }
  std::vector<Candidate> candidates;
  for (const auto& [a, b] : near) candidates.push_back({a, b});
  return join_candidates(objects, std::move(candidates), limits);
}

}  // namespace ctxmap::fusion
