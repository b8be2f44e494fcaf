#pragma once
// Places generated objects one stack at a time (a carrier and what stands on it) so that nothing
// intersects: footprints stay inside the reachable hall, off the driving lanes and corridors, and
// apart from every placed object (touching, within the tolerance, is allowed).

#include <string>
#include <vector>

#include "ctxmap/sim/footprint_geometry.hpp"
#include "ctxmap/sim/hall_layout.hpp"
#include "ctxmap/sim/scene.hpp"

namespace ctxmap::sim {

// A new object of a built-in kind (shelf, pallet, box, container, pallet_jack, forklift, barrier,
// charging_station, transfer_station, conveyor, tool_cabinet, amr, person) with its class,
// aliases, prefab and movability as the demo hall writes them; id and name come from the Placer.
ObjectSpec make_object(const std::string& kind);

// Footprints of objects in the world, resolving `on` chains among `objects` (a carrier must come
// before what it carries). stack[i] is the index of the bottom carrier of object i.
struct Footprints {
  std::vector<Box2> boxes;
  std::vector<int> stack;
};
Footprints object_footprints(const std::vector<ObjectSpec>& objects);

class Placer {
 public:
  Placer(const HallLayout& layout, double tolerance);

  // Zones no object may overlap (corridors of the route); lanes and cut-off floor are implicit.
  void keep_clear(const Box2& zone) { keep_clear_.push_back(zone); }
  // Places the stack when all of it fits: stack[0] stands on the floor at its pose, stack[k > 0]
  // has `on` = "#j" (stands on stack[j]). Assigns ids and names. Returns false and places nothing
  // otherwise.
  bool place(std::vector<ObjectSpec> stack);
  // Whether a footprint would fit (same rules as place()).
  bool fits(const Box2& box) const;

  const std::vector<ObjectSpec>& objects() const { return objects_; }
  std::vector<ObjectSpec> take() { return std::move(objects_); }

 private:
  const HallLayout& layout_;
  double tolerance_;
  std::vector<Box2> keep_clear_;
  std::vector<Box2> walls_;
  std::vector<ObjectSpec> objects_;
  std::vector<Box2> boxes_;
};

}  // namespace ctxmap::sim
