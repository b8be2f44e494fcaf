#include "ctxmap/core/calibration.hpp"

namespace ctxmap::core {

Iso3 Calibration::optical_from_base() const {
  return (base_to_camera.to_iso3() * body_from_optical()).inverse();
}

const LaserSpec* Calibration::find_laser(const std::string& name) const {
  for (const auto& l : lasers)
    if (l.name == name) return &l;
  return nullptr;
}

}  // namespace ctxmap::core
