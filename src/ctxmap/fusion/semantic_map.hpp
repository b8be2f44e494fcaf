#pragma once
// The contextual semantic map: every point of the geometric map GM with a class, an instance and a
// movability (paper, section IV-E), and the objects behind them.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "ctxmap/association/observation.hpp"
#include "ctxmap/core/geometry.hpp"
#include "ctxmap/core/semantics.hpp"

namespace ctxmap::fusion {

inline constexpr const char* kUnlabeled = "unlabeled";

struct SemanticPoint {
  core::Vec2 p;                         // map frame [m]
  std::string class_name = kUnlabeled;  // as the reasoning stage answered it
  int instance = 0;                     // cluster id; 0: no object
  core::Movability movability = core::Movability::kUnknown;
};

// One object of the map: a cluster with the reasoning stage's answer.
struct ObjectLabel {
  int instance = 0;  // cluster id
  std::string class_name = "unknown";
  core::Movability movability = core::Movability::kUnknown;
  std::string explanation;
  int views = 0;                     // observations in the cluster
  association::Footprint footprint;  // cells at `resolution`, map frame
  // For each cell a point of the object's observations fell in: how many of those observations
  // had a point there; sorted by cell key. Cells only dilation or hull filling added have none.
  std::vector<std::pair<std::int64_t, int>> cell_hits;
};

// Which object a cell claimed by several footprints goes to (fusion.cell_owner).
enum class CellOwner {
  kViews,  // the object seen in more views
  kShare,  // the object whose observations hit the cell in the larger share of its views
};

// "views" or "share", as the config key spells them; throws core::Error otherwise.
CellOwner parse_cell_owner(const std::string& name);

}  // namespace ctxmap::fusion
