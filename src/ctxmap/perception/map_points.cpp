#include "ctxmap/perception/map_points.hpp"

namespace ctxmap::perception {

void append_map_points(const std::vector<MapPoint>& map, const core::Pose2& pose,
                       const core::Calibration& calib, double range,
                       std::vector<LaserPoint>& points) {
  const core::Pose2 base_from_map = pose.inverse();
  const core::Vec2 eye(calib.base_to_camera.x, calib.base_to_camera.y);
  for (std::size_t i = 0; i < map.size(); ++i) {
    const core::Vec2 b = base_from_map.apply(map[i].p);
    if ((b - eye).norm() > range) continue;
    const auto laser = static_cast<std::size_t>(map[i].laser);
    const double z = laser < calib.lasers.size() ? calib.lasers[laser].extrinsics.z : 0.0;
    LaserPoint lp;
    lp.laser = -1;
    lp.beam = static_cast<int>(i);
    lp.p_base = core::Vec3(b.x(), b.y(), z);
    lp.gt_instance = map[i].gt_instance;
    points.push_back(lp);
  }
}

}  // namespace ctxmap::perception
