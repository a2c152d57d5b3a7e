#include "world/effects.hpp"

#include <cmath>

namespace cslens::world {

EffectMeasure classify_effect(const std::vector<Eigen::Isometry3d>& poses, const ObjectSpec& obj) {
  EffectMeasure m;
  if (poses.size() < 2) {
    m.effect = "does not move";
    return m;
  }
  Eigen::Vector3d d = poses.back().translation() - poses.front().translation();
  m.dx = d.x();
  m.dy = d.y();
  m.dz = d.z();
  Eigen::Vector3d z_obj = poses.back().linear().col(2);
  m.tilt_deg = std::acos(std::clamp(z_obj.z(), -1.0, 1.0)) * 180.0 / M_PI;
  for (size_t t = 1; t < poses.size(); ++t) {
    // Rotation between consecutive poses as a world-frame rotation vector; drop the vertical part.
    Eigen::AngleAxisd aa(poses[t].linear() * poses[t - 1].linear().transpose());
    Eigen::Vector3d r = aa.angle() * aa.axis();
    m.rolled_rad += r.head<2>().norm();
  }
  const double moved = d.head<2>().norm();
  const bool sphere = obj.shape == ObjectShape::Sphere;
  if (!sphere && m.tilt_deg > kFallenTiltDeg) m.effect = "falls over";
  else if (moved < kMovedThreshold) m.effect = "does not move";
  else if (m.rolled_rad * obj.half_extents.x() > 0.5 * moved) m.effect = "rolls";  // rolling, not sliding
  else if (-m.dx >= std::abs(m.dy)) m.effect = "slides toward";
  else m.effect = "slides sideways";
  return m;
}

}  // namespace cslens::world
