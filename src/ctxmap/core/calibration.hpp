#pragma once
// Everything needed to relate the robot's sensors: the camera model and where each sensor sits on
// the robot (base_link).

#include <string>
#include <vector>

#include "ctxmap/core/camera.hpp"
#include "ctxmap/core/scan.hpp"

namespace ctxmap::core {

struct Calibration {
  std::string camera_name = "camera";
  CameraModel camera;
  XyzRpy base_to_camera;  // camera body frame (x forward, z up) in base_link
  std::vector<LaserSpec> lasers;

  // Maps base_link points into the camera's optical frame.
  Iso3 optical_from_base() const;
  const LaserSpec* find_laser(const std::string& name) const;
  bool operator==(const Calibration&) const = default;
};

}  // namespace ctxmap::core
