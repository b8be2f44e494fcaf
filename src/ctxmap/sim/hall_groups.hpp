#pragma once
// Groups of touching objects set along a strip of floor (a wall band, one side of a corridor):
// staging goods, stations with what serves them, conveyor lines, cabinets, barrier runs, parked
// carriers. A strip has its own frame: a along it, b across it from the edge the groups stand at.

#include <vector>

#include "ctxmap/core/rng.hpp"
#include "ctxmap/sim/scene_placer.hpp"

namespace ctxmap::sim {

struct Strip {
  core::Vec2 origin = core::Vec2::Zero();
  core::Vec2 u = core::Vec2::UnitX();  // along the strip; v = u turned by +90 degrees
  double a0 = 0, a1 = 0;               // extent along u
  double b0 = 0, b1 = 0;               // extent along v
  bool at_lo = true;                   // groups stand against b0 (else against b1)

  core::Vec2 v() const { return {-u.y(), u.x()}; }
  double depth() const { return b1 - b0; }
  // Centre across the strip of an item `size` deep whose near side is `from` off the anchor edge.
  double b(double size, double from = 0) const {
    return at_lo ? b0 + from + 0.5 * size : b1 - from - 0.5 * size;
  }
  // The yaw (relative to u) that points an object's x axis away from the anchor edge.
  double facing() const;
  // The object placed at strip coordinates (a, b), its x axis turned by yaw_rel from u.
  ObjectSpec put(ObjectSpec o, double a, double b, double yaw_rel) const;
};

enum class Group {
  kStaging,
  kCharging,
  kTransfer,
  kConveyor,
  kCabinets,
  kBarriers,
  kCarrier,
  kPeople,
  kGap
};
constexpr int kGroupCount = 9;

// Places one group starting at `a` along the strip; returns the length used (0: nothing fitted).
double place_group(Group group, Placer& placer, const Strip& strip, double a, core::Rng& rng);

// A stack of goods for staging: a pallet (maybe with boxes on it), a container (maybe two), or a
// box; its footprint is extent(kind).
std::vector<ObjectSpec> goods_stack(int kind, core::Rng& rng);
core::Vec2 goods_extent(int kind);
constexpr int kGoodsKinds = 5;
// A pallet jack or forklift carrying a pallet (mobile), x along the carrier.
std::vector<ObjectSpec> carrier_stack(bool forklift);

}  // namespace ctxmap::sim
