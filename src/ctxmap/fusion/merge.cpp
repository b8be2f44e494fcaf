#include "ctxmap/fusion/merge.hpp"

#include <algorithm>
#include <iterator>
#include <map>
#include <unordered_map>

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
    association::Footprint u;
    std::set_union(m.footprint.begin(), m.footprint.end(), objects[i].footprint.begin(),
                   objects[i].footprint.end(), std::back_inserter(u));
    m.footprint = std::move(u);
    m.cell_hits = add_cell_hits(m.cell_hits, objects[i].cell_hits);
  }
  std::vector<ObjectLabel> out;
  for (auto& [root, o] : merged) out.push_back(std::move(o));
  std::sort(out.begin(), out.end(),
            [](const auto& a, const auto& b) { return a.instance < b.instance; });
  return out;
}

}  // namespace

std::vector<ObjectLabel> merge_pieces(const std::vector<ObjectLabel>& objects,
                                      const std::vector<std::vector<std::pair<int, int>>>& masks_of,
                                      const SameClass& same_class) {
  core::UnionFind sets(objects.size());
  std::map<std::pair<int, int>, std::vector<std::size_t>> holders;
  for (std::size_t i = 0; i < objects.size() && i < masks_of.size(); ++i)
    for (const auto& frame_mask : masks_of[i]) holders[frame_mask].push_back(i);
  for (const auto& [frame_mask, held_by] : holders)
    for (std::size_t a : held_by)
      for (std::size_t b : held_by)
        if (a < b && named_alike(objects[a], objects[b], same_class)) sets.unite(a, b);
  return join_sets(objects, sets);
}

std::vector<ObjectLabel> merge_alike(std::vector<ObjectLabel> objects, int reach,
                                     const SameClass& same_class) {
  if (reach < 0 || objects.size() < 2) return objects;
  core::UnionFind sets(objects.size());
  std::unordered_map<std::int64_t, std::vector<std::size_t>> owners;
  for (std::size_t i = 0; i < objects.size(); ++i)
    for (auto key : objects[i].footprint) owners[key].push_back(i);
  for (std::size_t i = 0; i < objects.size(); ++i)
    for (auto key : objects[i].footprint)
      for (int dx = -reach; dx <= reach; ++dx)
        for (int dy = -reach; dy <= reach; ++dy) {
          const auto it = owners.find(
              association::cell_key(association::cell_x(key) + dx, association::cell_y(key) + dy));
          if (it == owners.end()) continue;
          for (std::size_t j : it->second)
            if (j != i && named_alike(objects[i], objects[j], same_class)) sets.unite(i, j);
        }
  return join_sets(objects, sets);
}

}  // namespace ctxmap::fusion
