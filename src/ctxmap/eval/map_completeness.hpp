#pragma once
// Map completeness: how much of what the laser saw of each ground-truth object the point map GM
// holds (docs/map-completeness.md). The paper's metrics score labels on the map's points only, so
// they cannot see object surfaces that never made it into the map; this metric can.
//
// Definition. World cells of `cell_m` (cell (i, j) = [i * cell_m, (i + 1) * cell_m) x [j * cell_m,
// ...)). An object's cells are those that at least `min_hits` of its beams (ground-truth beam ids,
// endpoints placed with the true poses) end in. A cell is covered when a GM point, brought into
// the world frame, lies in the cell or one of its 8 neighbours (Chebyshev distance <= one cell).
// Completeness = covered cells / cells, pooled over cells: per object, per class (normalize_class
// of the object's class) and overall. Objects without a cell (never hit min_hits times in one
// cell) are not listed and count nowhere.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <unordered_map>
#include <vector>

#include "ctxmap/core/geometry.hpp"
#include "ctxmap/io/recording.hpp"

namespace ctxmap::eval {

struct CompletenessOptions {
  double cell_m = 0.05;
  int min_hits = 3;
};

// The cell of a world point, packed into one integer (x in the high, y in the low 32 bits).
std::int64_t completeness_cell(const core::Vec2& p, double cell_m);

// Beam hits per object and cell, fed one beam at a time so no beam list is ever held.
class ObjectCellCounter {
 public:
  explicit ObjectCellCounter(double cell_m) : cell_m_(cell_m) {}
  // instance: the beam's ground-truth id (> 0; others are ignored); p_world: its endpoint.
  void add(int instance, const core::Vec2& p_world);
  double cell_m() const { return cell_m_; }
  std::size_t beams() const { return beams_; }
  // Per object id, its cells hit at least min_hits times (sorted).
  std::unordered_map<int, std::vector<std::int64_t>> cells(int min_hits) const;

 private:
  double cell_m_;
  std::size_t beams_ = 0;
  std::unordered_map<int, std::unordered_map<std::int64_t, int>> counts_;
};

struct ObjectCompleteness {
  int id = 0;
  std::string name, class_name;
  double completeness = 0.0;
  long cells = 0, covered = 0;
};

struct ClassCompleteness {
  std::string name;  // normalize_class
  double completeness = 0.0;
  long cells = 0, covered = 0;
  int objects = 0;  // objects with at least one cell
};

struct MapCompleteness {
  double overall = 0.0;  // 0 when there is no cell at all
  long cells = 0, covered = 0;
  std::vector<ClassCompleteness> classes;   // by name
  std::vector<ObjectCompleteness> objects;  // by id
};

// gm_world: the GM's points in the world frame. objects: the ground truth (names, classes); beam
// ids of objects it does not list are ignored. The counter's cell size is the metric's.
MapCompleteness evaluate_completeness(const ObjectCellCounter& counter,
                                      const std::vector<core::Vec2>& gm_world,
                                      const std::vector<io::GtObject>& objects, int min_hits);

// {"overall", "cells", "covered", "classes": [{"name", "completeness", "cells", "objects"}],
// "objects": [{"id", "name", "class", "completeness", "cells"}]} (objects only when asked for).
nlohmann::json to_json(const MapCompleteness& m, bool with_objects = true);
// Overall, per class, and the `worst` objects with the lowest completeness (ties: more cells
// first, then lower id).
std::string to_text(const MapCompleteness& m, int worst = 10);
std::vector<ObjectCompleteness> worst_objects(const MapCompleteness& m, int count);

}  // namespace ctxmap::eval
