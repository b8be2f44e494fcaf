#include "ctxmap/sim/hall_groups.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ctxmap::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kHalfPi = 0.5 * std::numbers::pi;

int uniform_int(core::Rng& rng, int lo, int hi) {  // inclusive
  return lo + static_cast<int>(rng.uniform() * (hi - lo + 1)) % (hi - lo + 1);
}

ObjectSpec on_top(const std::string& kind, int carrier, double x, double y) {
  ObjectSpec o = make_object(kind);
  o.on = "#" + std::to_string(carrier);
  o.pose.x = x;
  o.pose.y = y;
  return o;
}

// Shifts a stack built around the origin to strip coordinates (only the bottom object has a
// world pose; the rest stand on it).
std::vector<ObjectSpec> at(std::vector<ObjectSpec> stack, const Strip& s, double a, double b,
                           double yaw_rel) {
  stack[0] = s.put(stack[0], a, b, yaw_rel);
  return stack;
}

// Goods in a grid of n_u x n_v touching stacks, against the anchor edge.
double staging(Placer& placer, const Strip& s, double a, core::Rng& rng) {
  const int kind = uniform_int(rng, 0, kGoodsKinds - 1);
  const bool turned = rng.bernoulli(0.3);
  core::Vec2 e = goods_extent(kind);
  if (turned) e = core::Vec2(e.y(), e.x());
  const int n_v = std::min(2, static_cast<int>(std::floor(s.depth() / e.y())));
  if (n_v < 1) return 0;
  const int rows = uniform_int(rng, 1, kind == 4 ? std::min(n_v, 2) : n_v);
  const int cols = uniform_int(rng, 2, 4);
  int placed_cols = 0;
  for (int i = 0; i < cols; ++i) {
    bool any = false;
    for (int j = 0; j < rows; ++j) {
      if (j > 0 && rng.bernoulli(0.15)) continue;  // a gap in the back rows now and then
      any |= placer.place(at(goods_stack(kind, rng), s, a + (i + 0.5) * e.x(),
                             s.b(e.y(), j * e.y()), turned ? kHalfPi : 0.0));
    }
    if (!any) break;
    placed_cols = i + 1;
  }
  return placed_cols * e.x();
}

double charging(Placer& placer, const Strip& s, double a, core::Rng& rng) {
  const double c = a + 0.8;
  if (!placer.place({s.put(make_object("charging_station"), c, s.b(0.61), s.facing())})) return 0;
  // An AMR docked at the contacts, facing the station.
  if (rng.bernoulli(0.6))
    placer.place({s.put(make_object("amr"), c, s.b(0.93, 0.61), s.facing() + kPi)});
  return 1.6;
}

double transfer(Placer& placer, const Strip& s, double a, core::Rng& rng) {
  if (!placer.place({s.put(make_object("transfer_station"), a + 0.65, s.b(1.3), s.facing())}))
    return 0;
  double used = 1.3;
  if (rng.bernoulli(0.5) &&
      placer.place({s.put(make_object("person"), a + 1.3 + 0.31, s.b(0.32, 0.3), s.facing())}))
    used += 0.62;
  return used;
}

double conveyor(Placer& placer, const Strip& s, double a, core::Rng& rng) {
  const int n = uniform_int(rng, 1, 3);
  double used = 0;
  for (int i = 0; i < n; ++i) {
    if (!placer.place({s.put(make_object("conveyor"), a + used + 1.5, s.b(0.97), 0.0)})) break;
    used += 3.0;
  }
  if (used == 0) return 0;
  // A transfer station at the end of the line, touching it.
  if (rng.bernoulli(0.5) &&
      placer.place({s.put(make_object("transfer_station"), a + used + 0.65, s.b(1.3), s.facing())}))
    used += 1.3;
  if (rng.bernoulli(0.4))
    placer.place({s.put(make_object("person"), a + 0.5 * used, s.b(0.32, 0.97), s.facing() + kPi)});
  return used;
}

double cabinets(Placer& placer, const Strip& s, double a, core::Rng& rng) {
  const int n = uniform_int(rng, 1, 4);
  double used = 0;
  for (int i = 0; i < n; ++i) {
    if (!placer.place({s.put(make_object("tool_cabinet"), a + used + 0.39, s.b(0.47), 0.0)})) break;
    used += 0.78;
  }
  if (used > 0 && rng.bernoulli(0.3))
    placer.place({s.put(make_object("person"), a + 0.5 * used, s.b(0.32, 0.47), s.facing() + kPi)});
  return used;
}

// A run of barriers along the far edge of the strip (the lane side of a wall band).
double barriers(Placer& placer, const Strip& s, double a, core::Rng& rng) {
  const int n = uniform_int(rng, 1, 3);
  Strip far = s;
  far.at_lo = !s.at_lo;
  double used = 0;
  for (int i = 0; i < n; ++i) {
    if (!placer.place({far.put(make_object("barrier"), a + used + 1.075, far.b(0.25), 0.0)})) break;
    used += 2.15;
  }
  return used;
}

double carrier(Placer& placer, const Strip& s, double a, core::Rng& rng) {
  const bool forklift = rng.bernoulli(0.4);
  // A forklift's pallet sticks out 0.45 m in front of it (load point 1.2 m ahead, pallet 1.2 m).
  const double len = forklift ? 3.35 : 1.58, wid = forklift ? 1.06 : 0.8;
  if (s.depth() < wid) return 0;
  const bool flip = rng.bernoulli(0.5);
  const double c = forklift ? (flip ? a + 1.9 : a + 1.45) : a + 0.79;
  if (!placer.place(at(carrier_stack(forklift), s, c, s.b(wid), flip ? kPi : 0.0))) return 0;
  return len;
}

double people(Placer& placer, const Strip& s, double a, core::Rng& rng) {
  if (rng.bernoulli(0.6))
    return placer.place({s.put(make_object("person"), a + 0.31, s.b(0.32, rng.uniform(0, 0.4)),
                               s.facing() + rng.uniform(-0.5, 0.5))})
               ? 0.62
               : 0;
  return placer.place({s.put(make_object("amr"), a + 0.465, s.b(0.61), 0.0)}) ? 0.93 : 0;
}

}  // namespace

double Strip::facing() const {
  return at_lo ? kHalfPi : -kHalfPi;
}

ObjectSpec Strip::put(ObjectSpec o, double a, double b, double yaw_rel) const {
  const core::Vec2 p = origin + a * u + b * v();
  o.pose.x = p.x();
  o.pose.y = p.y();
  o.pose.yaw = core::normalize_angle(std::atan2(u.y(), u.x()) + yaw_rel);
  return o;
}

core::Vec2 goods_extent(int kind) {
  if (kind <= 1) return {1.2, 0.8};
  if (kind <= 3) return {1.24, 0.84};
  return {0.6, 0.4};
}

std::vector<ObjectSpec> goods_stack(int kind, core::Rng& rng) {
  std::vector<ObjectSpec> stack;
  if (kind <= 1) {
    stack.push_back(make_object("pallet"));
    if (kind == 1) {
      // One large carton covering most of the deck, or two side by side.
      const int n = uniform_int(rng, 1, 2);
      for (int i = 0; i < n; ++i) {
        ObjectSpec box = on_top("box", 0, n == 1 ? 0.0 : (i ? 0.3 : -0.3), 0.0);
        box.scale =
            n == 1 ? std::array<double, 3>{1.8, 1.8, 1.5} : std::array<double, 3>{1, 1.8, 1.2};
        stack.push_back(box);
      }
    }
  } else if (kind <= 3) {
    stack.push_back(make_object("container"));
    if (kind == 3 && rng.bernoulli(0.5)) stack.push_back(on_top("container", 0, 0, 0));
  } else {
    stack.push_back(make_object("box"));
    if (rng.bernoulli(0.15)) stack.push_back(on_top("box", 0, 0, 0));
  }
  return stack;
}

std::vector<ObjectSpec> carrier_stack(bool forklift) {
  std::vector<ObjectSpec> stack{make_object(forklift ? "forklift" : "pallet_jack")};
  ObjectSpec load = on_top("pallet", 0, forklift ? 0.1 : 0.0, 0.0);
  load.movability = "mobile";
  load.aliases =
      forklift ? std::vector<std::string>{"pallet on forklift", "euro pallet"}
               : std::vector<std::string>{"pallet on pallet jack", "euro pallet", "loaded pallet"};
  stack.push_back(load);
  return stack;
}

double place_group(Group group, Placer& placer, const Strip& s, double a, core::Rng& rng) {
  switch (group) {
    case Group::kStaging:
      return staging(placer, s, a, rng);
    case Group::kCharging:
      return charging(placer, s, a, rng);
    case Group::kTransfer:
      return transfer(placer, s, a, rng);
    case Group::kConveyor:
      return conveyor(placer, s, a, rng);
    case Group::kCabinets:
      return cabinets(placer, s, a, rng);
    case Group::kBarriers:
      return barriers(placer, s, a, rng);
    case Group::kCarrier:
      return carrier(placer, s, a, rng);
    case Group::kPeople:
      return people(placer, s, a, rng);
    case Group::kGap:
      return rng.uniform(1.0, 3.0);
  }
  return 0;
}

}  // namespace ctxmap::sim
