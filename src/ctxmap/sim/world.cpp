#include "ctxmap/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "ctxmap/core/error.hpp"
#include "ctxmap/core/polygon.hpp"
#include "ctxmap/sim/prefabs.hpp"

namespace ctxmap::sim {
namespace {

using core::Iso3;
using core::Vec2;
using core::Vec3;

constexpr double kPi = std::numbers::pi;

Vec3 to_albedo(const Rgb& c) {
  return Vec3(c[0], c[1], c[2]) / 255.0;
}

Texture parse_texture(const std::string& name) {
  static const std::map<std::string, Texture> table = {
      {"plain", Texture::kPlain},     {"wood", Texture::kWood},       {"noise", Texture::kNoise},
      {"stripes", Texture::kStripes}, {"checker", Texture::kChecker}, {"metal", Texture::kMetal}};
  return table.at(name);
}

// Lattice value noise in [0, 1]: deterministic, smooth, cheap; enough for concrete and cardboard.
double hash3(int x, int y, int z) {
  std::uint64_t h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ULL ^
                    static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4FULL ^
                    static_cast<std::uint64_t>(z) * 0x165667B19E3779F9ULL;
  h ^= h >> 29;
  h *= 0xBF58476D1CE4E5B9ULL;
  h ^= h >> 32;
  return (h & 0xFFFFFF) / double(0xFFFFFF);
}

// Smooth value noise in [0, 1] from a tiling 256 x 256 lattice: cheap enough for every pixel.
// 3D points are folded onto the plane, which is invisible on the flat faces it textures.
double value_noise(const Vec3& p) {
  constexpr int kN = 256;
  static const std::vector<float> lattice = [] {
    std::vector<float> t(kN * kN);
    for (int y = 0; y < kN; ++y)
      for (int x = 0; x < kN; ++x) t[y * kN + x] = static_cast<float>(hash3(x, y, 0));
    return t;
  }();
  const double u = p.x() + 0.5 * p.z(), v = p.y() + 0.83 * p.z();
  const double fu = std::floor(u), fv = std::floor(v);
  double tu = u - fu, tv = v - fv;
  tu = tu * tu * (3 - 2 * tu);
  tv = tv * tv * (3 - 2 * tv);
  const int x0 = static_cast<int>(static_cast<long long>(fu) & (kN - 1));
  const int y0 = static_cast<int>(static_cast<long long>(fv) & (kN - 1));
  const int x1 = (x0 + 1) & (kN - 1), y1 = (y0 + 1) & (kN - 1);
  const double a = lattice[y0 * kN + x0], b = lattice[y0 * kN + x1];
  const double c = lattice[y1 * kN + x0], d = lattice[y1 * kN + x1];
  return (a + (b - a) * tu) * (1 - tv) + (c + (d - c) * tu) * tv;
}

double fract(double v) {
  return v - std::floor(v);
}

// Face coordinates of a local point on a box face: u to the right and v up, as seen by a viewer
// in front of the face.
Vec2 face_uv(int axis, double sign, const Vec3& p) {
  switch (axis) {
    case 0:
      return {sign * p.y(), p.z()};
    case 1:
      return {-sign * p.x(), p.z()};
    default:
      return {-p.y(), p.x()};
  }
}

cv::Mat render_label(const LabelSpec& spec) {
  constexpr double kPixelsPerMetre = 500.0;
  const int cols = std::max(16, static_cast<int>(spec.width * kPixelsPerMetre));
  const int rows = std::max(8, static_cast<int>(spec.height * kPixelsPerMetre));
  auto bgr = [](const Rgb& c) { return cv::Scalar(c[2], c[1], c[0]); };
  cv::Mat img(rows, cols, CV_8UC3, bgr(spec.background));
  // Lines split on '|', each fitted to the plate with a margin.
  std::vector<std::string> lines;
  std::string cur;
  for (char ch : spec.text) {
    if (ch == '|') {
      lines.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  lines.push_back(cur);
  const int font = cv::FONT_HERSHEY_DUPLEX;
  const double line_h = rows * 0.8 / lines.size();
  double scale = 1e9;
  for (const auto& l : lines) {
    int base = 0;
    const cv::Size s = cv::getTextSize(l.empty() ? " " : l, font, 1.0, 2, &base);
    scale = std::min({scale, cols * 0.9 / s.width, line_h * 0.75 / s.height});
  }
  const int thickness = std::max(2, static_cast<int>(scale * 2.2));
  for (std::size_t i = 0; i < lines.size(); ++i) {
    int base = 0;
    const cv::Size s = cv::getTextSize(lines[i], font, scale, thickness, &base);
    const double cy = rows * 0.1 + line_h * (i + 0.5);
    cv::putText(img, lines[i], cv::Point((cols - s.width) / 2, static_cast<int>(cy + s.height / 2)),
                font, scale, bgr(spec.text_color), thickness, cv::LINE_AA);
  }
  cv::rectangle(img, cv::Rect(0, 0, cols, rows), bgr(spec.text_color), std::max(2, rows / 40));
  return img;
}

Label make_label(const LabelSpec& spec, const Vec3& half) {
  Label l;
  l.axis = spec.face[1] == 'x' ? 0 : spec.face[1] == 'y' ? 1 : 2;
  l.sign = spec.face[0] == '-' ? -1.0 : 1.0;
  // The plate sits centred on the face; face coordinates follow face_uv.
  double uc = 0, vc = 0;
  if (l.axis == 2) vc = 0;
  uc += spec.offset_u;
  vc += spec.offset_v;
  (void)half;
  l.u0 = uc - 0.5 * spec.width;
  l.u1 = uc + 0.5 * spec.width;
  l.v0 = vc - 0.5 * spec.height;
  l.v1 = vc + 0.5 * spec.height;
  l.image = render_label(spec);
  return l;
}

void update_aabb(Primitive& p) {
  p.aabb_min = Vec3::Constant(1e300);
  p.aabb_max = Vec3::Constant(-1e300);
  for (const Vec3& c : p.corners()) {
    p.aabb_min = p.aabb_min.cwiseMin(c);
    p.aabb_max = p.aabb_max.cwiseMax(c);
  }
}

// Points on the outline of a primitive's horizontal extent, for footprints.
std::vector<Vec3> outline_points(const Primitive& p) {
  std::vector<Vec3> local;
  if (p.shape == Shape::kBox) {
    for (const Vec3& c : p.corners()) local.push_back(p.local_from_world * c);
  } else {
    const double h = p.half_size.z();
    const bool sphere = p.shape == Shape::kSphere;
    for (int i = 0; i < 24; ++i) {
      const double a = 2 * kPi * i / 24;
      for (double z : {-h, h})
        local.emplace_back(p.radius * std::cos(a), p.radius * std::sin(a), sphere ? 0.0 : z);
    }
    if (sphere)
      for (double z : {-h, h}) local.emplace_back(0, 0, z);
  }
  std::vector<Vec3> world;
  for (const auto& l : local) world.push_back(p.world_from_local * l);
  return world;
}

}  // namespace

std::array<Vec3, 8> Primitive::corners() const {
  std::array<Vec3, 8> out;
  const Vec3 h = (shape == Shape::kBox) ? half_size : Vec3(radius, radius, half_size.z());
  for (int i = 0; i < 8; ++i) {
    const Vec3 l((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
    out[i] = world_from_local * l;
  }
  return out;
}

World::World(const Scene& scene) : hall_(scene.hall) {
  const auto& d = hall_.lighting.direction;
  light_dir_ = Vec3(d[0], d[1], d[2]).normalized();
  add_structure(scene);

  // Carriers are placed before what they carry; the scene loader has rejected cycles.
  std::map<std::string, const ObjectSpec*> by_name;
  for (const auto& o : scene.objects) by_name[o.name] = &o;
  std::map<std::string, Iso3> placed;
  std::map<std::string, Vec3> load_points;
  std::map<std::string, int> ids;
  std::function<Iso3(const ObjectSpec&)> place = [&](const ObjectSpec& o) -> Iso3 {
    if (auto it = placed.find(o.name); it != placed.end()) return it->second;
    Iso3 parent = Iso3::Identity();
    if (!o.on.empty()) {
      const ObjectSpec& carrier = *by_name.at(o.on);
      parent = place(carrier);
      parent.translate(load_points.at(carrier.name));
    }
    Iso3 local = Iso3::Identity();
    local.translate(Vec3(o.pose.x, o.pose.y, 0));
    local.rotate(Eigen::AngleAxisd(o.pose.yaw, Vec3::UnitZ()));
    const Iso3 world_from_object = parent * local;
    placed[o.name] = world_from_object;

    PrefabModel model;
    if (!o.prefab.empty()) model = build_prefab(o.prefab, o.scale, o.color);
    model.parts.insert(model.parts.end(), o.parts.begin(), o.parts.end());
    if (o.prefab.empty()) {
      // A hand-built object carries things on top of its parts' bounding box.
      double top = 0;
      for (const auto& p : o.parts) top = std::max(top, p.pose.z + 0.5 * p.size[2]);
      model.load_point = Vec3(0, 0, top);
      if (!o.labels.empty() && !model.parts.empty()) model.label_part = 0;
    }
    load_points[o.name] = model.load_point.value_or(Vec3::Zero());
    add_object(o, world_from_object, model.parts, model.label_part, model.label_face, o.labels);
    objects_.back().carrier_id = o.on.empty() ? 0 : by_name.at(o.on)->id;
    return world_from_object;
  };
  for (const auto& o : scene.objects) place(o);
  std::sort(objects_.begin(), objects_.end(),
            [](const ObjectInfo& a, const ObjectInfo& b) { return a.id < b.id; });
}

int World::add_primitive(Primitive p) {
  p.local_from_world = p.world_from_local.inverse();
  update_aabb(p);
  primitives_.push_back(std::move(p));
  return static_cast<int>(primitives_.size()) - 1;
}

void World::add_structure(const Scene& scene) {
  const HallSpec& h = scene.hall;
  Primitive floor;
  floor.shape = Shape::kFloor;
  floor.material.albedo = to_albedo(h.floor_color);
  floor.material.texture = Texture::kNoise;
  floor.half_size = Vec3(1e4, 1e4, 0);
  add_primitive(floor);
  Primitive ceiling;
  ceiling.shape = Shape::kCeiling;
  ceiling.world_from_local.translation() = Vec3(0, 0, h.height);
  ceiling.half_size = Vec3(1e4, 1e4, 0);
  ceiling.material.albedo = to_albedo(h.ceiling_color);
  add_primitive(ceiling);

  auto wall = [&](Vec2 a, Vec2 b, double thickness, double height, const Rgb& color) {
    const Vec2 dir = b - a;
    Primitive p;
    p.shape = Shape::kBox;
    p.world_from_local.translation() =
        Vec3(0.5 * (a.x() + b.x()), 0.5 * (a.y() + b.y()), 0.5 * height);
    p.world_from_local.linear() =
        Eigen::AngleAxisd(std::atan2(dir.y(), dir.x()), Vec3::UnitZ()).toRotationMatrix();
    p.half_size = Vec3(0.5 * dir.norm(), 0.5 * thickness, 0.5 * height);
    p.material.albedo = to_albedo(color);
    p.material.texture = Texture::kNoise;
    p.material.texture_scale = 0.6;
    add_primitive(p);
  };
  const double t = h.wall_thickness, X = h.size_x, Y = h.size_y;
  wall({-t, -0.5 * t}, {X + t, -0.5 * t}, t, h.height, h.wall_color);
  wall({-t, Y + 0.5 * t}, {X + t, Y + 0.5 * t}, t, h.height, h.wall_color);
  wall({-0.5 * t, 0}, {-0.5 * t, Y}, t, h.height, h.wall_color);
  wall({X + 0.5 * t, 0}, {X + 0.5 * t, Y}, t, h.height, h.wall_color);
  for (const auto& w : h.walls) {
    const bool own = w.color[0] != 0 || w.color[1] != 0 || w.color[2] != 0;
    wall({w.from[0], w.from[1]}, {w.to[0], w.to[1]}, w.thickness,
         w.height > 0 ? w.height : h.height, own ? w.color : h.wall_color);
  }
}

void World::add_object(const ObjectSpec& spec, const Iso3& world_from_object,
                       const std::vector<PartSpec>& parts, int label_part,
                       const std::string& label_face, const std::vector<LabelSpec>& object_labels) {
  ObjectInfo info;
  info.id = spec.id;
  info.name = spec.name;
  info.class_name = spec.class_name;
  info.movability = core::parse_movability(spec.movability).value_or(core::Movability::kUnknown);
  info.aliases = spec.aliases;
  info.world_from_object = world_from_object;
  info.pose = core::to_pose2(world_from_object);

  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  std::vector<Vec2> outline;
  const Iso3 object_from_world = world_from_object.inverse();
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const PartSpec& part = parts[i];
    Primitive p;
    p.shape = part.shape == "box"        ? Shape::kBox
              : part.shape == "cylinder" ? Shape::kCylinder
                                         : Shape::kSphere;
    p.world_from_local = world_from_object * part.pose.to_iso3();
    if (p.shape == Shape::kBox) {
      p.half_size = 0.5 * Vec3(part.size[0], part.size[1], part.size[2]);
    } else {
      p.radius = part.radius > 0 ? part.radius : 0.5 * part.size[0];
      p.half_size =
          Vec3(p.radius, p.radius, p.shape == Shape::kSphere ? p.radius : 0.5 * part.size[2]);
    }
    p.instance = spec.id;
    p.material.albedo = to_albedo(part.color);
    p.material.texture = parse_texture(part.texture);
    p.material.texture_scale = part.texture_scale;
    if (p.shape == Shape::kBox) {
      for (const auto& l : part.labels) p.labels.push_back(make_label(l, p.half_size));
      if (static_cast<int>(i) == label_part)
        for (LabelSpec l : object_labels) {
          if (l.face == "+x" && label_face != "+x") l.face = label_face;
          p.labels.push_back(make_label(l, p.half_size));
        }
    }
    const int idx = add_primitive(p);
    info.primitives.push_back(idx);
    for (const Vec3& w : outline_points(primitives_[idx])) {
      outline.emplace_back(w.x(), w.y());
      const Vec3 o = object_from_world * w;
      lo = lo.cwiseMin(o);
      hi = hi.cwiseMax(o);
    }
  }
  info.footprint = core::convex_hull(outline);
  info.box_center = world_from_object * (0.5 * (lo + hi));
  info.box_size = hi - lo;
  objects_.push_back(std::move(info));
}

std::optional<Hit> World::intersect(int index, const Vec3& origin, const Vec3& dir, double t_min,
                                    double t_max) const {
  return intersect_local(index, primitives_[index].local_from_world * origin, origin, dir, t_min,
                         t_max);
}

namespace {

// Floor and ceiling: horizontal planes at the primitive's height, hit from the facing side only.
std::optional<Hit> intersect_plane(const Primitive& p, int index, const Vec3& origin,
                                   const Vec3& dir, double t_min, double t_max) {
  Hit hit;
  hit.primitive = index;
  const double h = p.world_from_local.translation().z();
  if (std::abs(dir.z()) < 1e-12) return std::nullopt;
  const double t = (h - origin.z()) / dir.z();
  const bool facing = p.shape == Shape::kFloor ? dir.z() < 0 : dir.z() > 0;
  if (!facing || t <= t_min || t >= t_max) return std::nullopt;
  hit.t = t;
  hit.local_point = origin + t * dir - Vec3(0, 0, h);
  hit.local_normal = Vec3(0, 0, p.shape == Shape::kFloor ? 1.0 : -1.0);
  return hit;
}

// Slabs; o and d in the box's frame.
std::optional<Hit> intersect_box(const Primitive& p, int index, const Vec3& o, const Vec3& d,
                                 double t_min, double t_max) {
  Hit hit;
  hit.primitive = index;
  double t0 = t_min, t1 = t_max;
  int axis = -1;
  double sign = 0;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-15) {
      if (o[a] < -p.half_size[a] || o[a] > p.half_size[a]) return std::nullopt;
      continue;
    }
    double ta = (-p.half_size[a] - o[a]) / d[a];
    double tb = (p.half_size[a] - o[a]) / d[a];
    double s = -1.0;
    if (ta > tb) {
      std::swap(ta, tb);
      s = 1.0;
    }
    if (ta > t0) {
      t0 = ta;
      axis = a;
      sign = s;
    }
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::nullopt;
  }
  if (axis < 0) return std::nullopt;  // origin inside the box: not a visible surface
  hit.t = t0;
  hit.local_point = o + t0 * d;
  hit.local_normal = Vec3::Zero();
  hit.local_normal[axis] = sign;
  return hit;
}

std::optional<Hit> intersect_sphere(const Primitive& p, int index, const Vec3& o, const Vec3& d,
                                    double t_min, double t_max) {
  Hit hit;
  hit.primitive = index;
  const double b = o.dot(d);
  const double c = o.squaredNorm() - p.radius * p.radius;
  const double disc = b * b - c;
  if (disc < 0) return std::nullopt;
  const double t = -b - std::sqrt(disc);
  if (t <= t_min || t >= t_max) return std::nullopt;
  hit.t = t;
  hit.local_point = o + t * d;
  hit.local_normal = hit.local_point / p.radius;
  return hit;
}

// Cylinder along local z: the side, then the caps.
std::optional<Hit> intersect_cylinder(const Primitive& p, int index, const Vec3& o, const Vec3& d,
                                      double t_min, double t_max) {
  Hit hit;
  hit.primitive = index;
  const double r2 = p.radius * p.radius, h = p.half_size.z();
  double best = t_max;
  Vec3 normal = Vec3::Zero();
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-15) {
    const double b = o.x() * d.x() + o.y() * d.y();
    const double c = o.x() * o.x() + o.y() * o.y() - r2;
    const double disc = b * b - a * c;
    if (disc >= 0) {
      const double t = (-b - std::sqrt(disc)) / a;
      if (t > t_min && t < best && std::abs(o.z() + t * d.z()) <= h) {
        best = t;
        const Vec3 q = o + t * d;
        normal = Vec3(q.x(), q.y(), 0) / p.radius;
      }
    }
  }
  if (std::abs(d.z()) > 1e-15) {
    for (double cap : {-h, h}) {
      const double t = (cap - o.z()) / d.z();
      if (t <= t_min || t >= best) continue;
      if ((cap > 0) != (d.z() < 0)) continue;  // only caps facing the ray
      const Vec3 q = o + t * d;
      if (q.x() * q.x() + q.y() * q.y() <= r2) {
        best = t;
        normal = Vec3(0, 0, cap > 0 ? 1.0 : -1.0);
      }
    }
  }
  if (best >= t_max) return std::nullopt;
  hit.t = best;
  hit.local_point = o + best * d;
  hit.local_normal = normal;
  return hit;
}

}  // namespace

std::optional<Hit> World::intersect_local(int index, const Vec3& o, const Vec3& origin,
                                          const Vec3& dir, double t_min, double t_max) const {
  const Primitive& p = primitives_[index];
  if (p.shape == Shape::kFloor || p.shape == Shape::kCeiling)
    return intersect_plane(p, index, origin, dir, t_min, t_max);
  const Vec3 d = p.local_from_world.linear() * dir;
  if (p.shape == Shape::kBox) return intersect_box(p, index, o, d, t_min, t_max);
  if (p.shape == Shape::kSphere) return intersect_sphere(p, index, o, d, t_min, t_max);
  return intersect_cylinder(p, index, o, d, t_min, t_max);
}

std::optional<Hit> World::cast(const Vec3& origin, const Vec3& dir, double t_max,
                               const std::vector<int>* candidates) const {
  std::optional<Hit> best;
  double limit = t_max;
  auto test = [&](int i) {
    if (auto h = intersect(i, origin, dir, 1e-9, limit)) {
      limit = h->t;
      best = h;
    }
  };
  if (candidates) {
    for (int i : *candidates) test(i);
  } else {
    for (int i = 0; i < static_cast<int>(primitives_.size()); ++i) test(i);
  }
  return best;
}

Vec3 World::shade(const Hit& hit, const Vec3& ray_dir) const {
  const Primitive& p = primitives_[hit.primitive];
  const Material& m = p.material;
  const Vec3& q = hit.local_point;
  Vec3 albedo = m.albedo;
  const double s = m.texture_scale;
  switch (m.texture) {
    case Texture::kPlain:
      break;
    case Texture::kWood: {
      const double grain =
          std::sin(2 * kPi * (q.y() * 22.0 + q.z() * 30.0 + 0.6 * std::sin(q.x() * 4.0)) / s);
      albedo *= 0.88 + 0.08 * grain +
                0.1 * (value_noise(Vec3(q.x() * 3, q.y() * 40, q.z() * 40) / s) - 0.5);
      break;
    }
    case Texture::kNoise: {
      const double n = 0.6 * value_noise(q * (6.0 / s)) + 0.4 * value_noise(q * (23.0 / s));
      albedo *= 0.88 + 0.24 * n;
      break;
    }
    case Texture::kStripes: {
      const bool dark = static_cast<int>(std::floor((q.x() + q.y() + q.z()) / (0.12 * s))) % 2 != 0;
      if (dark) albedo = Vec3(0.08, 0.08, 0.08);
      break;
    }
    case Texture::kChecker: {
      const double cell = 0.05 * s;
      const bool wire =
          fract(q.x() / cell) < 0.18 || fract(q.y() / cell) < 0.18 || fract(q.z() / cell) < 0.18;
      albedo *= wire ? 1.25 : 0.35;
      break;
    }
    case Texture::kMetal:
      albedo *= 0.93 + 0.1 * value_noise(Vec3(q.x() * 60, q.y() * 3, q.z() * 3) / s);
      break;
  }
  if (p.shape == Shape::kFloor) {
    for (const auto& mk : hall_.markings) {
      const Vec2 a(mk.from[0], mk.from[1]), b(mk.to[0], mk.to[1]), x(q.x(), q.y());
      const Vec2 ab = b - a;
      const double len2 = ab.squaredNorm();
      const double u = len2 > 0 ? std::clamp((x - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      if ((a + u * ab - x).norm() <= 0.5 * mk.width)
        albedo = to_albedo(mk.color) * (0.9 + 0.1 * value_noise(Vec3(q.x(), q.y(), 0) * 30));
    }
  }
  for (const Label& l : p.labels) {
    if (std::abs(hit.local_normal[l.axis] - l.sign) > 1e-9) continue;
    // Face coordinates are centred on the face, whose centre is the part's origin shifted along the
    // axis.
    const Vec2 uv = face_uv(l.axis, l.sign, q);
    if (uv.x() < l.u0 || uv.x() > l.u1 || uv.y() < l.v0 || uv.y() > l.v1) continue;
    const double cu = (uv.x() - l.u0) / (l.u1 - l.u0) * (l.image.cols - 1);
    const double cv_ = (l.v1 - uv.y()) / (l.v1 - l.v0) * (l.image.rows - 1);
    const int c0 = std::clamp(static_cast<int>(cu), 0, l.image.cols - 2);
    const int r0 = std::clamp(static_cast<int>(cv_), 0, l.image.rows - 2);
    const double fu = std::clamp(cu - c0, 0.0, 1.0), fv = std::clamp(cv_ - r0, 0.0, 1.0);
    Vec3 c = Vec3::Zero();
    for (int dr = 0; dr < 2; ++dr)
      for (int dc = 0; dc < 2; ++dc) {
        const cv::Vec3b px = l.image.at<cv::Vec3b>(r0 + dr, c0 + dc);
        const double w = (dr ? fv : 1 - fv) * (dc ? fu : 1 - fu);
        c += w * Vec3(px[2], px[1], px[0]) / 255.0;
      }
    albedo = c;
  }
  Vec3 n = p.world_from_local.linear() * hit.local_normal;
  if (n.dot(ray_dir) > 0) n = -n;
  const LightingSpec& light = hall_.lighting;
  const double key = std::max(0.0, n.dot(light_dir_));
  // A weaker fill from the opposite horizontal direction and a hemisphere term stand in for the
  // bounce light of a real hall, so faces turned away from the key light stay readable.
  const Vec3 fill_dir = Vec3(-light_dir_.x(), -light_dir_.y(), 0.4 * light_dir_.z()).normalized();
  const double diffuse = key + 0.35 * std::max(0.0, n.dot(fill_dir));
  const double ambient = light.ambient * (0.8 + 0.2 * n.z());
  double specular = 0.0;
  if (m.texture == Texture::kMetal) {
    const Vec3 r = ray_dir - 2 * ray_dir.dot(n) * n;
    specular = 0.25 * std::pow(std::max(0.0, r.dot(light_dir_)), 24.0);
  }
  return albedo * (ambient + light.diffuse * diffuse) + Vec3::Constant(specular);
}

}  // namespace ctxmap::sim
