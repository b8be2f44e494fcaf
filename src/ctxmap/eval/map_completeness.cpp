#include "ctxmap/eval/map_completeness.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_set>

#include "ctxmap/eval/semantic_metrics.hpp"

namespace ctxmap::eval {

namespace {

std::int64_t pack(std::int64_t ix, std::int64_t iy) {
  return static_cast<std::int64_t>(
      (static_cast<std::uint64_t>(static_cast<std::uint32_t>(ix)) << 32) |
      static_cast<std::uint32_t>(iy));
}

void unpack(std::int64_t key, std::int32_t& ix, std::int32_t& iy) {
  const auto u = static_cast<std::uint64_t>(key);
  ix = static_cast<std::int32_t>(static_cast<std::uint32_t>(u >> 32));
  iy = static_cast<std::int32_t>(static_cast<std::uint32_t>(u & 0xffffffffu));
}

double fraction(long covered, long cells) {
  return cells > 0 ? static_cast<double>(covered) / static_cast<double>(cells) : 0.0;
}

bool covered_cell(const std::unordered_set<std::int64_t>& gm, std::int64_t key) {
  std::int32_t ix = 0, iy = 0;
  unpack(key, ix, iy);
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      if (gm.count(pack(std::int64_t{ix} + dx, std::int64_t{iy} + dy))) return true;
  return false;
}

}  // namespace

std::int64_t completeness_cell(const core::Vec2& p, double cell_m) {
  return pack(static_cast<std::int64_t>(std::floor(p.x() / cell_m)),
              static_cast<std::int64_t>(std::floor(p.y() / cell_m)));
}

void ObjectCellCounter::add(int instance, const core::Vec2& p_world) {
  if (instance <= 0 || !std::isfinite(p_world.x()) || !std::isfinite(p_world.y())) return;
  ++beams_;
  ++counts_[instance][completeness_cell(p_world, cell_m_)];
}

std::unordered_map<int, std::vector<std::int64_t>> ObjectCellCounter::cells(int min_hits) const {
  std::unordered_map<int, std::vector<std::int64_t>> out;
  for (const auto& [id, counts] : counts_) {
    std::vector<std::int64_t> cells;
    for (const auto& [key, n] : counts)
      if (n >= min_hits) cells.push_back(key);
    if (cells.empty()) continue;
    std::sort(cells.begin(), cells.end());
    out[id] = std::move(cells);
  }
  return out;
}

MapCompleteness evaluate_completeness(const ObjectCellCounter& counter,
                                      const std::vector<core::Vec2>& gm_world,
                                      const std::vector<io::GtObject>& objects, int min_hits) {
  std::unordered_set<std::int64_t> gm;
  gm.reserve(gm_world.size());
  for (const auto& p : gm_world)
    if (std::isfinite(p.x()) && std::isfinite(p.y()))
      gm.insert(completeness_cell(p, counter.cell_m()));
  const auto cells = counter.cells(min_hits);
  MapCompleteness m;
  std::map<std::string, ClassCompleteness> classes;
  for (const auto& o : objects) {  // objects.yaml order is id order after sorting below
    const auto it = cells.find(o.id);
    if (it == cells.end()) continue;
    ObjectCompleteness oc{o.id, o.name, normalize_class(o.class_name), 0.0, 0, 0};
    oc.cells = static_cast<long>(it->second.size());
    for (const auto key : it->second) oc.covered += covered_cell(gm, key) ? 1 : 0;
    oc.completeness = fraction(oc.covered, oc.cells);
    ClassCompleteness& c = classes[oc.class_name];
    c.name = oc.class_name;
    c.cells += oc.cells;
    c.covered += oc.covered;
    ++c.objects;
    m.cells += oc.cells;
    m.covered += oc.covered;
    m.objects.push_back(std::move(oc));
  }
  std::sort(m.objects.begin(), m.objects.end(),
            [](const auto& a, const auto& b) { return a.id < b.id; });
  for (auto& [name, c] : classes) {
    c.completeness = fraction(c.covered, c.cells);
    m.classes.push_back(c);
  }
  m.overall = fraction(m.covered, m.cells);
  return m;
}

std::vector<ObjectCompleteness> worst_objects(const MapCompleteness& m, int count) {
  std::vector<ObjectCompleteness> v = m.objects;
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
    if (a.completeness != b.completeness) return a.completeness < b.completeness;
    if (a.cells != b.cells) return a.cells > b.cells;
    return a.id < b.id;
  });
  if (static_cast<int>(v.size()) > count) v.resize(static_cast<std::size_t>(std::max(count, 0)));
  return v;
}

nlohmann::json to_json(const MapCompleteness& m, bool with_objects) {
  nlohmann::json j = {{"overall", m.overall}, {"cells", m.cells}, {"covered", m.covered}};
  j["classes"] = nlohmann::json::array();
  for (const auto& c : m.classes)
    j["classes"].push_back({{"name", c.name},
                            {"completeness", c.completeness},
                            {"cells", c.cells},
                            {"covered", c.covered},
                            {"objects", c.objects}});
  if (!with_objects) return j;
  j["objects"] = nlohmann::json::array();
  for (const auto& o : m.objects)
    j["objects"].push_back({{"id", o.id},
                            {"name", o.name},
                            {"class", o.class_name},
                            {"completeness", o.completeness},
                            {"cells", o.cells},
                            {"covered", o.covered}});
  return j;
}

std::string to_text(const MapCompleteness& m, int worst) {
  std::string s = fmt::format("  overall {:.3f} ({} of {} cells)\n", m.overall, m.covered, m.cells);
  for (const auto& c : m.classes)
    s += fmt::format("  {:<20} {:.3f} ({} of {} cells, {} objects)\n", c.name, c.completeness,
                     c.covered, c.cells, c.objects);
  const auto w = worst_objects(m, worst);
  if (!w.empty()) s += fmt::format("  worst {} objects:\n", w.size());
  for (const auto& o : w)
    s += fmt::format("    {:>5} {:<24} {:<16} {:.3f} ({} of {} cells)\n", o.id, o.name,
                     o.class_name, o.completeness, o.covered, o.cells);
  return s;
}

}  // namespace ctxmap::eval
