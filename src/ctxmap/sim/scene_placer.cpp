#include "ctxmap/sim/scene_placer.hpp"

#include <cmath>
#include <map>

#include "ctxmap/core/error.hpp"

namespace ctxmap::sim {
namespace {

struct Kind {
  std::string class_name, prefab, movability;
  std::vector<std::string> aliases;
};

const std::map<std::string, Kind>& kinds() {
  static const std::map<std::string, Kind> table = {
      {"shelf", {"shelf", "shelf", "immovable", {"rack", "pallet rack", "shelving"}}},
      {"pallet", {"pallet", "euro_pallet", "movable", {"euro pallet", "wooden pallet"}}},
      {"box", {"box", "box", "movable", {"cardboard box", "carton", "package"}}},
      {"container",
       {"container", "container", "movable", {"lattice box", "mesh container", "cage", "bin"}}},
      {"pallet_jack",
       {"pallet jack", "pallet_jack", "mobile", {"hand pallet truck", "pallet truck"}}},
      {"forklift", {"forklift", "forklift", "mobile", {"fork lift", "forklift truck"}}},
      {"barrier", {"barrier", "barrier", "immovable", {"safety barrier", "guard rail", "railing"}}},
      {"charging_station",
       {"charging station", "charging_station", "immovable", {"charger", "charging dock"}}},
      {"transfer_station",
       {"transfer station",
        "transfer_station",
        "immovable",
        {"handover station", "loading station"}}},
      {"conveyor", {"conveyor", "conveyor", "immovable", {"conveyor belt", "roller conveyor"}}},
      {"tool_cabinet",
       {"tool cabinet",
        "tool_cabinet",
        "mobile",
        {"tool trolley", "tool cart", "rolling cabinet"}}},
      {"amr", {"amr", "amr", "mobile", {"mobile robot", "autonomous mobile robot", "agv"}}},
      {"person", {"person", "person", "mobile", {"human", "worker", "operator"}}},
  };
  return table;
}

Box2 own_box(const ObjectSpec& o, const core::Vec2& center, double yaw) {
  const core::Vec2 e = prefab_extent(o.prefab);
  Box2 b;
  b.center = center;
  b.yaw = yaw;
  b.half = 0.5 * core::Vec2(e.x() * o.scale[0], e.y() * o.scale[1]);
  return b;
}

}  // namespace

ObjectSpec make_object(const std::string& kind) {
  const auto it = kinds().find(kind);
  if (it == kinds().end()) throw core::Error("unknown object kind '" + kind + "'");
  ObjectSpec o;
  o.class_name = it->second.class_name;
  o.prefab = it->second.prefab;
  o.movability = it->second.movability;
  o.aliases = it->second.aliases;
  if (kind == "charging_station")
    o.labels.push_back({.text = "CHARGING STATION", .width = 1.5, .height = 0.4});
  if (kind == "transfer_station")
    o.labels.push_back({.text = "TRANSFER STATION", .width = 1.25, .height = 0.36});
  return o;
}

Footprints object_footprints(const std::vector<ObjectSpec>& objects) {
  struct Placed {
    core::Vec2 load;  // world position of the load point
    double yaw;
    int stack;
  };
  std::map<std::string, Placed> by_name;
  Footprints out;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const ObjectSpec& o = objects[i];
    core::Vec2 origin(0, 0);
    double base_yaw = 0;
    int stack = static_cast<int>(i);
    if (!o.on.empty()) {
      const auto it = by_name.find(o.on);
      if (it == by_name.end())
        throw core::Error("object '" + o.name + "' stands on '" + o.on + "', not placed before it");
      origin = it->second.load;
      base_yaw = it->second.yaw;
      stack = it->second.stack;
    }
    const double c = std::cos(base_yaw), s = std::sin(base_yaw);
    const core::Vec2 center =
        origin + core::Vec2(c * o.pose.x - s * o.pose.y, s * o.pose.x + c * o.pose.y);
    const double yaw = base_yaw + o.pose.yaw;
    const core::Vec2 load = prefab_load_xy(o.prefab, o.scale);
    const double cy = std::cos(yaw), sy = std::sin(yaw);
    by_name[o.name] = {
        center + core::Vec2(cy * load.x() - sy * load.y(), sy * load.x() + cy * load.y()), yaw,
        stack};
    out.boxes.push_back(own_box(o, center, yaw));
    out.stack.push_back(stack);
  }
  return out;
}

Placer::Placer(const HallLayout& layout, double tolerance)
    : layout_(layout), tolerance_(tolerance) {
  for (const WallSpec& w : layout.walls) walls_.push_back(wall_box(w));
}

bool Placer::fits(const Box2& box) const {
  const Box2 hall = Box2::axis_aligned(0, 0, layout_.size_x, layout_.size_y);
  if (!contains(hall, box, 1e-6) || layout_.is_blocked(box)) return false;
  auto clear_of = [&](const std::vector<Box2>& others) {
    for (const Box2& o : others) {
      if ((o.center - box.center).norm() > o.radius() + box.radius()) continue;
      if (overlap_depth(o, box) > tolerance_) return false;
    }
    return true;
  };
  return clear_of(walls_) && clear_of(layout_.lanes) && clear_of(keep_clear_) && clear_of(boxes_);
}

bool Placer::place(std::vector<ObjectSpec> stack) {
  const int first_id = static_cast<int>(objects_.size()) + 1;
  for (std::size_t k = 0; k < stack.size(); ++k) {
    ObjectSpec& o = stack[k];
    o.id = first_id + static_cast<int>(k);
    std::string stem = o.class_name;
    for (char& ch : stem)
      if (ch == ' ') ch = '_';
    o.name = stem + "_" + std::to_string(o.id);
    if (!o.on.empty()) o.on = stack[std::stoul(o.on.substr(1))].name;
    o.pose.x = round_to(o.pose.x, 0.001);
    o.pose.y = round_to(o.pose.y, 0.001);
    o.pose.yaw = round_to(o.pose.yaw, 1e-6);
  }
  // Footprints of the stack alone: its members may overlap each other (a pallet over jack forks).
  const Footprints f = object_footprints(stack);
  for (const Box2& b : f.boxes)
    if (!fits(b)) return false;
  for (std::size_t k = 0; k < stack.size(); ++k) {
    objects_.push_back(std::move(stack[k]));
    boxes_.push_back(f.boxes[k]);
  }
  return true;
}

}  // namespace ctxmap::sim
