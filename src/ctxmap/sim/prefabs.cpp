#include "ctxmap/sim/prefabs.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>

#include "ctxmap/core/error.hpp"

namespace ctxmap::sim {
namespace {

constexpr double kPi = std::numbers::pi;

// Builds parts in unscaled model coordinates; scaling happens once at the end.
class Builder {
 public:
  explicit Builder(Rgb main) : main_(main) {}

  PartSpec& box(double cx, double cy, double cz, double sx, double sy, double sz, Rgb color,
                const std::string& texture = "plain") {
    PartSpec p;
    p.shape = "box";
    p.pose.x = cx, p.pose.y = cy, p.pose.z = cz;
    p.size = {sx, sy, sz};
    p.color = color;
    p.texture = texture;
    model.parts.push_back(p);
    return model.parts.back();
  }
  // Box given by its floor-level bottom: z0 is the bottom face height.
  PartSpec& block(double cx, double cy, double z0, double sx, double sy, double sz, Rgb color,
                  const std::string& texture = "plain") {
    return box(cx, cy, z0 + 0.5 * sz, sx, sy, sz, color, texture);
  }
  // Cylinder along axis 'x', 'y' or 'z' through (cx, cy, cz).
  PartSpec& cylinder(double cx, double cy, double cz, double r, double length, char axis, Rgb color,
                     const std::string& texture = "plain") {
    PartSpec p;
    p.shape = "cylinder";
    p.pose.x = cx, p.pose.y = cy, p.pose.z = cz;
    if (axis == 'x') p.pose.pitch = kPi / 2;
    if (axis == 'y') p.pose.roll = kPi / 2;
    p.size = {2 * r, 2 * r, length};
    p.radius = r;
    p.color = color;
    p.texture = texture;
    model.parts.push_back(p);
    return model.parts.back();
  }
  PartSpec& sphere(double cx, double cy, double cz, double r, Rgb color) {
    PartSpec p;
    p.shape = "sphere";
    p.pose.x = cx, p.pose.y = cy, p.pose.z = cz;
    p.size = {2 * r, 2 * r, 2 * r};
    p.radius = r;
    p.color = color;
    model.parts.push_back(p);
    return model.parts.back();
  }
  void label_on_last(const std::string& face) {
    model.label_part = static_cast<int>(model.parts.size()) - 1;
    model.label_face = face;
  }
  Rgb main() const { return main_; }

  PrefabModel model;

 private:
  Rgb main_;
};

constexpr Rgb kWood{196, 158, 108};
constexpr Rgb kDark{45, 45, 48};
constexpr Rgb kSteel{150, 152, 158};
constexpr Rgb kBlack{25, 25, 25};
constexpr Rgb kRubber{30, 30, 32};

void euro_pallet(Builder& b) {
  // EUR pallet 1.2 x 0.8 x 0.144 m: bottom boards, nine blocks, stringers and a slatted deck.
  const Rgb w = b.main();
  for (double y : {-0.35, 0.0, 0.35}) b.block(0, y, 0.0, 1.2, 0.1, 0.022, w, "wood");
  for (double x : {-0.525, 0.0, 0.525})
    for (double y : {-0.35, 0.0, 0.35}) b.block(x, y, 0.022, 0.145, 0.1, 0.078, w, "wood");
  for (double x : {-0.525, 0.0, 0.525}) b.block(x, 0, 0.1, 0.145, 0.8, 0.022, w, "wood");
  for (double y : {-0.3275, -0.17, 0.0, 0.17, 0.3275})
    b.block(0, y, 0.122, 1.2, y == 0.0 ? 0.145 : 0.1, 0.022, w, "wood");
  b.model.load_point = core::Vec3(0, 0, 0.144);
}

void pallet_jack(Builder& b) {
  // Hand pallet truck: two forks pointing along +x, hydraulic unit, steering wheel and handle at
  // -x.
  const Rgb body = b.main();
  for (double y : {-0.19, 0.19}) {
    b.block(0.0, y, 0.03, 1.15, 0.16, 0.06, kDark, "metal");
    b.cylinder(0.5, y, 0.04, 0.04, 0.12, 'y', kRubber);
  }
  b.block(-0.65, 0, 0.03, 0.16, 0.54, 0.12, kDark, "metal");
  b.block(-0.72, 0, 0.15, 0.22, 0.3, 0.3, body, "metal");
  b.cylinder(-0.75, -0.1, 0.09, 0.09, 0.05, 'y', kRubber);
  b.cylinder(-0.75, 0.1, 0.09, 0.09, 0.05, 'y', kRubber);
  auto& handle = b.cylinder(-0.88, 0, 0.82, 0.025, 0.75, 'z', body, "metal");
  handle.pose.pitch = -0.25;
  b.cylinder(-0.98, 0, 1.2, 0.025, 0.32, 'y', kBlack);
  b.model.load_point = core::Vec3(0, 0, 0.09);
}

void forklift(Builder& b) {
  // Counterbalance forklift facing +x: chassis, counterweight, overhead guard, mast and forks.
  const Rgb body = b.main();
  b.block(-0.2, 0, 0.18, 1.5, 1.0, 0.75, body, "metal");
  b.block(-1.05, 0, 0.18, 0.3, 1.0, 0.9, kDark, "metal");
  b.block(-0.3, 0, 0.93, 0.6, 0.6, 0.35, kDark);
  for (double x : {0.35, -0.8})
    for (double y : {-0.45, 0.45}) {
      auto& post = b.cylinder(x, y, 1.55, 0.035, 1.25, 'z', kDark, "metal");
      post.pose.pitch = x > 0 ? -0.12 : 0.0;
    }
  b.block(-0.2, 0, 2.15, 1.3, 1.0, 0.06, kDark, "metal");
  for (double y : {-0.42, 0.42}) b.cylinder(0.35, y, 0.3, 0.3, 0.22, 'y', kRubber);
  for (double y : {-0.4, 0.4}) b.cylinder(-0.85, y, 0.24, 0.24, 0.2, 'y', kRubber);
  for (double y : {-0.32, 0.32}) b.block(0.65, y, 0.04, 0.08, 0.1, 2.3, kDark, "metal");
  b.block(0.68, 0, 0.35, 0.05, 0.74, 0.12, kDark, "metal");
  b.block(0.68, 0, 1.1, 0.05, 0.74, 0.12, kDark, "metal");
  for (double y : {-0.25, 0.25}) b.block(1.2, y, 0.03, 1.0, 0.12, 0.04, kSteel, "metal");
  b.model.load_point = core::Vec3(1.2, 0, 0.07);
}

void shelf(Builder& b) {
  // Pallet rack bay 2.7 x 1.1 x 2.4 m: blue uprights, orange beams, three levels.
  const Rgb upright = b.main();
  const Rgb beam{235, 120, 25};
  for (double x : {-1.33, 1.33})
    for (double y : {-0.5, 0.5}) b.block(x, y, 0, 0.08, 0.08, 2.4, upright, "metal");
  for (double x : {-1.33, 1.33}) {
    b.block(x, 0, 0.08, 0.05, 1.0, 0.05, upright, "metal");
    b.block(x, 0, 1.2, 0.05, 1.0, 0.05, upright, "metal");
  }
  for (double z : {0.1, 1.0, 1.8})
    for (double y : {-0.5, 0.5}) b.block(0, y, z, 2.6, 0.06, 0.1, beam, "metal");
  for (double z : {0.2, 1.1, 1.9}) b.block(0, 0, z, 2.6, 1.0, 0.025, kSteel, "metal");
  // Stored goods, part of the rack's appearance (a rack is seldom empty).
  const Rgb carton{178, 140, 95};
  b.block(-0.7, 0, 1.125, 0.8, 0.7, 0.5, carton, "noise");
  b.block(0.6, -0.1, 1.125, 0.6, 0.6, 0.35, carton, "noise");
  b.block(-0.3, 0, 1.925, 1.1, 0.8, 0.4, Rgb{60, 110, 170});
}

void carton_box(Builder& b) {
  const Rgb c = b.main();
  b.block(0, 0, 0, 0.6, 0.4, 0.4, c, "noise");
  b.block(0, 0, 0.4, 0.6, 0.06, 0.003, Rgb{205, 180, 130});  // tape along the lid
}

void container(Builder& b) {
  // Lattice box pallet (gitterbox) 1.24 x 0.835 x 0.97 m: steel frame with mesh walls.
  const Rgb c = b.main();
  for (double x : {-0.58, 0.58})
    for (double y : {-0.38, 0.38}) b.block(x, y, 0, 0.08, 0.08, 0.97, c, "metal");
  b.block(0, 0, 0.03, 1.2, 0.8, 0.12, c, "metal");
  auto& walls = b.block(0, 0, 0.15, 1.16, 0.76, 0.8, Rgb{120, 125, 130}, "checker");
  walls.texture_scale = 0.5;
  b.block(0, 0, 0.93, 1.24, 0.835, 0.04, c, "metal");
}

void barrier(Builder& b) {
  // Safety barrier 2 m long: striped posts, top and knee rails, and a low kick rail.
  const Rgb c = b.main();
  for (double x : {-0.95, 0.95}) {
    b.cylinder(x, 0, 0.55, 0.05, 1.1, 'z', c, "stripes");
    b.block(x, 0, 0, 0.25, 0.25, 0.02, kDark);
  }
  b.block(0, 0, 1.0, 1.9, 0.06, 0.08, c, "stripes");
  b.block(0, 0, 0.55, 1.9, 0.05, 0.06, c, "stripes");
  b.block(0, 0, 0.05, 1.9, 0.04, 0.16, c, "stripes");
}

void charging_station(Builder& b) {
  // Floor-standing AMR charger: a cabinet with contact plates at bumper height and a sign on top.
  const Rgb c = b.main();
  b.block(0, 0, 0, 0.35, 0.8, 1.1, c, "metal");
  b.block(0.19, 0, 0.15, 0.04, 0.4, 0.12, kSteel, "metal");
  b.block(0.0, 0, 1.1, 0.1, 0.1, 0.5, kDark, "metal");
  b.block(0.06, 0, 1.55, 0.04, 1.6, 0.45, Rgb{250, 250, 245});
  b.label_on_last("+x");
  b.block(-0.1, 0, 0, 0.6, 1.0, 0.015, kDark);
}

void transfer_station(Builder& b) {
  // Load hand-over stand for AMRs: a table-height roller bed on a closed base, and a sign board on
  // two posts along its back edge so that the text shows above a load.
  const Rgb c = b.main();
  b.block(0, 0, 0, 1.3, 0.9, 0.62, c, "metal");
  for (double x = -0.55; x <= 0.56; x += 0.1)
    b.cylinder(x, 0, 0.66, 0.035, 0.86, 'y', kSteel, "metal");
  for (double y : {-0.47, 0.47}) b.block(0, y, 0.62, 1.3, 0.05, 0.1, kDark, "metal");
  for (double y : {-0.5, 0.5}) b.block(-0.63, y, 0.62, 0.04, 0.04, 0.9, kDark, "metal");
  b.block(-0.63, 0, 1.05, 0.03, 1.3, 0.42, Rgb{250, 250, 245});
  b.label_on_last("+x");
  b.model.load_point = core::Vec3(0, 0, 0.695);
}

void conveyor(Builder& b) {
  // Roller conveyor 3 x 0.8 m at 0.75 m: legs, side frames, rollers, low stiffeners, motor.
  const Rgb c = b.main();
  for (double x : {-1.4, 0.0, 1.4})
    for (double y : {-0.38, 0.38}) b.block(x, y, 0, 0.06, 0.06, 0.72, c, "metal");
  for (double y : {-0.38, 0.38}) {
    b.block(0, y, 0.1, 2.9, 0.04, 0.06, c, "metal");
    b.block(0, y, 0.68, 3.0, 0.05, 0.12, c, "metal");
  }
  for (double x = -1.45; x <= 1.46; x += 0.1)
    b.cylinder(x, 0, 0.76, 0.03, 0.72, 'y', kSteel, "metal");
  b.block(1.1, 0.48, 0.4, 0.3, 0.16, 0.2, Rgb{40, 90, 160}, "metal");
  b.model.load_point = core::Vec3(0, 0, 0.79);
}

void tool_cabinet(Builder& b) {
  // Rolling tool cabinet: drawers in a red body on four casters, push handle at -x.
  const Rgb c = b.main();
  for (double x : {-0.28, 0.28})
    for (double y : {-0.17, 0.17}) {
      b.cylinder(x, y, 0.045, 0.045, 0.04, 'y', kRubber);
      b.block(x, y, 0.085, 0.06, 0.06, 0.03, kSteel, "metal");
    }
  b.block(0, 0, 0.1, 0.7, 0.45, 0.9, c, "metal");
  for (double z : {0.25, 0.45, 0.62, 0.78, 0.9})
    b.block(0.353, 0, z, 0.008, 0.36, 0.02, kSteel, "metal");
  b.block(0, 0, 1.0, 0.72, 0.47, 0.03, kDark);
  b.cylinder(-0.4, 0, 0.85, 0.015, 0.4, 'y', kSteel, "metal");
}

void amr(Builder& b) {
  // Autonomous mobile robot: low flat body with bumper, status light strip and lidar.
  const Rgb c = b.main();
  b.block(0, 0, 0.04, 0.9, 0.6, 0.26, c, "metal");
  b.block(0, 0, 0.3, 0.86, 0.56, 0.03, kDark);
  b.block(0.0, 0, 0.2, 0.91, 0.61, 0.025, Rgb{40, 200, 255});
  b.block(0.46, 0, 0.06, 0.03, 0.55, 0.12, kRubber);
  b.cylinder(0.38, 0.23, 0.35, 0.04, 0.06, 'z', kBlack);
  for (double x : {-0.3, 0.3})
    for (double y : {-0.27, 0.27}) b.cylinder(x, y, 0.04, 0.04, 0.05, 'y', kRubber);
  b.model.load_point = core::Vec3(0, 0, 0.33);
}

void person(Builder& b) {
  // A standing worker in trousers and a high-visibility vest, facing +x.
  const Rgb trousers{40, 50, 80};
  const Rgb vest = b.main();
  const Rgb skin{225, 180, 150};
  for (double y : {-0.1, 0.1}) {
    b.cylinder(0, y, 0.43, 0.075, 0.86, 'z', trousers);
    b.block(0.05, y, 0, 0.26, 0.11, 0.08, kBlack);
  }
  b.block(0, 0, 0.86, 0.26, 0.42, 0.6, vest);
  for (double z : {1.0, 1.25}) b.block(0, 0, z, 0.27, 0.43, 0.05, Rgb{215, 220, 225}, "metal");
  for (double y : {-0.26, 0.26}) b.cylinder(0.02, y, 1.1, 0.05, 0.55, 'z', vest);
  b.cylinder(0, 0, 1.51, 0.05, 0.1, 'z', skin);
  b.sphere(0, 0, 1.66, 0.11, skin);
}

struct PrefabDef {
  void (*build)(Builder&);
  Rgb color;
};

const std::map<std::string, PrefabDef>& prefabs() {
  static const std::map<std::string, PrefabDef> table = {
      {"euro_pallet", {euro_pallet, kWood}},
      {"pallet_jack", {pallet_jack, Rgb{210, 40, 35}}},
      {"forklift", {forklift, Rgb{245, 190, 20}}},
      {"shelf", {shelf, Rgb{30, 80, 170}}},
      {"box", {carton_box, Rgb{180, 140, 95}}},
      {"container", {container, Rgb{95, 100, 105}}},
      {"barrier", {barrier, Rgb{250, 200, 0}}},
      {"charging_station", {charging_station, Rgb{0, 120, 190}}},
      {"transfer_station", {transfer_station, Rgb{90, 160, 90}}},
      {"conveyor", {conveyor, Rgb{110, 115, 120}}},
      {"tool_cabinet", {tool_cabinet, Rgb{200, 30, 30}}},
      {"amr", {amr, Rgb{230, 230, 232}}},
      {"person", {person, Rgb{255, 120, 0}}},
  };
  return table;
}

}  // namespace

std::vector<std::string> prefab_names() {
  std::vector<std::string> names;
  for (const auto& [name, def] : prefabs()) names.push_back(name);
  return names;
}

PrefabModel build_prefab(const std::string& name, const std::array<double, 3>& scale,
                         const Rgb& color) {
  const auto it = prefabs().find(name);
  if (it == prefabs().end()) {
    std::string known;
    for (const auto& n : prefab_names()) known += (known.empty() ? "" : ", ") + n;
    throw core::Error("unknown prefab '" + name + "' (known: " + known + ")");
  }
  const bool custom = color[0] != 0 || color[1] != 0 || color[2] != 0;
  Builder b(custom ? color : it->second.color);
  it->second.build(b);
  PrefabModel model = std::move(b.model);
  if (!model.load_point) {
    // Without a dedicated load surface, loads stand on top of the model's bounding box.
    double top = 0;
    for (const auto& p : model.parts) {
      const bool lying = p.shape != "box" && (p.pose.roll != 0 || p.pose.pitch != 0);
      const double half_height = p.shape == "sphere" || lying ? 0.5 * p.size[0] : 0.5 * p.size[2];
      top = std::max(top, p.pose.z + half_height);
    }
    model.load_point = core::Vec3(0, 0, top);
  }
  // Scaling by the object's axes keeps rotated parts (handles, posts) attached only when the scale
  // is uniform; non-uniform scales are meant for boxy models (boxes, racks, stations).
  for (auto& p : model.parts) {
    p.pose.x *= scale[0];
    p.pose.y *= scale[1];
    p.pose.z *= scale[2];
    const bool axis_aligned = p.pose.roll == 0 && p.pose.pitch == 0;
    if (p.shape == "box" || axis_aligned) {
      p.size = {p.size[0] * scale[0], p.size[1] * scale[1], p.size[2] * scale[2]};
      if (p.radius > 0) p.radius *= std::min(scale[0], scale[1]);
    } else {
      const double s = std::cbrt(scale[0] * scale[1] * scale[2]);
      p.size = {p.size[0] * s, p.size[1] * s, p.size[2] * s};
      p.radius *= s;
    }
  }
  model.load_point = core::Vec3(model.load_point->x() * scale[0], model.load_point->y() * scale[1],
                                model.load_point->z() * scale[2]);
  return model;
}

}  // namespace ctxmap::sim
