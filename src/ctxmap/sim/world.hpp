#pragma once
// The scene turned into world-frame primitives that both the camera renderer and the laser
// simulator intersect, so that images, masks and scans all come from one geometry.

#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ctxmap/core/geometry.hpp"
#include "ctxmap/core/semantics.hpp"
#include "ctxmap/sim/scene.hpp"

namespace ctxmap::sim {

enum class Shape { kBox, kCylinder, kSphere, kFloor, kCeiling };
enum class Texture { kPlain, kWood, kNoise, kStripes, kChecker, kMetal };

struct Label {
  int axis = 0;           // face normal axis in the part frame (0 x, 1 y, 2 z)
  double sign = 1.0;      // +1 / -1 face
  double u0, u1, v0, v1;  // plate rectangle in face coordinates [m]
  cv::Mat image;          // BGR, row 0 at the top of the plate
};

struct Material {
  core::Vec3 albedo{0.5, 0.5, 0.5};  // linear 0..1, RGB
  Texture texture = Texture::kPlain;
  double texture_scale = 1.0;
};

struct Primitive {
  Shape shape = Shape::kBox;
  core::Iso3 world_from_local = core::Iso3::Identity();
  core::Iso3 local_from_world = core::Iso3::Identity();
  core::Vec3 half_size = core::Vec3::Zero();  // box half extents; cylinder (r, r, half length)
  double radius = 0.0;
  int instance = 0;  // 0 = structure (walls, floor, ceiling)
  Material material;
  std::vector<Label> labels;
  core::Vec3 aabb_min = core::Vec3::Zero();  // world-frame bounds
  core::Vec3 aabb_max = core::Vec3::Zero();
  std::array<core::Vec3, 8> corners() const;  // world corners of the local bounding box
};

struct Hit {
  double t = 0.0;  // distance along the (unit) ray
  int primitive = -1;
  core::Vec3 local_point;   // hit point in the primitive frame
  core::Vec3 local_normal;  // outward unit normal in the primitive frame
};

struct ObjectInfo {
  int id = 0;
  std::string name;
  std::string class_name;
  core::Movability movability = core::Movability::kUnknown;
  std::vector<std::string> aliases;
  int carrier_id = 0;
  core::Pose2 pose;
  core::Iso3 world_from_object = core::Iso3::Identity();
  std::vector<int> primitives;
  core::Vec3 box_center = core::Vec3::Zero();  // oriented by the object's yaw
  core::Vec3 box_size = core::Vec3::Zero();
  std::vector<core::Vec2> footprint;  // convex hull of the parts, counter-clockwise
};

class World {
 public:
  explicit World(const Scene& scene);

  const std::vector<Primitive>& primitives() const { return primitives_; }
  const std::vector<ObjectInfo>& objects() const { return objects_; }
  const HallSpec& hall() const { return hall_; }
  core::Vec3 light_direction() const { return light_dir_; }

  // Intersects one primitive; t must exceed t_min and be below t_max.
  std::optional<Hit> intersect(int primitive, const core::Vec3& origin, const core::Vec3& dir,
                               double t_min, double t_max) const;
  // Same with the ray origin already in the primitive's frame (a camera casts all its rays from one
  // origin, so the renderer transforms it once per frame).
  std::optional<Hit> intersect_local(int primitive, const core::Vec3& local_origin,
                                     const core::Vec3& origin, const core::Vec3& dir, double t_min,
                                     double t_max) const;
  // Nearest hit among the given candidates (all primitives when candidates is null).
  std::optional<Hit> cast(const core::Vec3& origin, const core::Vec3& dir, double t_max,
                          const std::vector<int>* candidates = nullptr) const;
  // Shaded surface colour (linear RGB 0..1) at a hit, before camera effects.
  core::Vec3 shade(const Hit& hit, const core::Vec3& ray_dir) const;

 private:
  void add_structure(const Scene& scene);
  void add_object(const ObjectSpec& spec, const core::Iso3& world_from_object,
                  const std::vector<PartSpec>& parts, int label_part, const std::string& label_face,
                  const std::vector<LabelSpec>& object_labels);
  int add_primitive(Primitive p);

  HallSpec hall_;
  core::Vec3 light_dir_;
  std::vector<Primitive> primitives_;
  std::vector<ObjectInfo> objects_;
};

}  // namespace ctxmap::sim
